// SPDX-License-Identifier: MIT
// The routes: each parses its request, calls the queue or the stores, and serialises. One
// exception handler turns ApiError into problem details; anything else is a 500 that names no
// internals beyond the message. The route table also writes /api/openapi.json, so the document
// lists exactly the routes that exist.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "api_error.hpp"
#include "case/case_json.hpp"
#include "database_store.hpp"
#include "db.hpp"
#include "events.hpp"
#include "http_guard.hpp"
#include "http_service.hpp"
#include "io/aero_database_hdf5.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/history_file.hpp"
#include "io/sha256.hpp"
#include "job_queue.hpp"
#include "outcome_rows.hpp"
#include "result_store.hpp"
#include "study_expander.hpp"
#include "study_store.hpp"
#include "surface_snapshots.hpp"

// Last: it brings <resolv.h>, whose _res macro breaks Eigen's headers if they come after it.
#include <httplib.h>

namespace rollsim::server {
namespace {

using json = nlohmann::json;

const std::set<std::string> kRunStates = {
    "queued", "running", "succeeded", "failed", "cancelled", "dead"};

// A route as the table holds it: the OpenAPI path template and the pattern httplib matches.
struct Route {
  std::string method;  // GET | POST | PUT (an upload)
  std::string path;    // OpenAPI template, e.g. /api/runs/{id}
  std::string summary;
  std::vector<std::string> query;  // query parameters it accepts
  std::function<void(const httplib::Request&, httplib::Response&)> handler;
  bool writes = false;  // needs the bearer token when one is set
  // Instead of `handler`, for a PUT whose body is a file: it reads the body itself, up to
  // options.checkpoint_limit; every other body must fit options.body_limit.
  std::function<void(const httplib::Request&, httplib::Response&, const httplib::ContentReader&)>
      upload = nullptr;
};

std::string pattern_of(const std::string& path) {
  return std::regex_replace(path, std::regex(R"(\{[a-z_]+\})"), R"((\d+))");
}

// Serialising cannot throw: invalid UTF-8 (which the guard keeps out of requests) would be
// replaced rather than end the request, or the process when it happens in the error handler.
std::string dump_text(const json& body) {
  return body.dump(-1, ' ', false, json::error_handler_t::replace);
}

void send_json(httplib::Response& res, const json& body, int status = 200) {
  res.status = status;
  res.set_content(dump_text(body), "application/json");
}

void send_problem(httplib::Response& res, const ApiError& e, std::int64_t request_id = 0) {
  json body = {
      {"type", "about:blank"}, {"title", e.title}, {"status", e.status}, {"detail", e.what()}};
  if (!e.problems.empty()) {
    json problems = json::array();
    for (const FieldProblem& p : e.problems) {
      problems.push_back({{"path", p.path}, {"detail", p.detail}});
    }
    body["errors"] = problems;
  }
  if (request_id > 0) body["request_id"] = request_id;
  res.status = e.status;
  res.set_content(dump_text(body), "application/problem+json");
}

// The {id} of the path; one too large to be any row's is simply not found.
std::int64_t id_of(const httplib::Request& req) {
  const std::string text = req.matches[1].str();
  if (text.size() > 18) throw ApiError(404, "Not found", "no resource " + text.substr(0, 40));
  return std::stoll(text);
}

// The 404 of a route about one run or one study that does not exist.
void require_run(Db& db, const httplib::Request& req) {
  if (!StudyStore(db).case_json(id_of(req))) {
    throw ApiError(404, "Not found", "no run " + req.matches[1].str());
  }
}
void require_study(Db& db, const httplib::Request& req) {
  if (!StudyStore(db).study(id_of(req))) {
    throw ApiError(404, "Not found", "no study " + req.matches[1].str());
  }
}

template <class Rows>
json json_array(const Rows& rows) {
  json items = json::array();
  for (const auto& r : rows) items.push_back(to_json(r));
  return items;
}

// Refuses query parameters the route does not know, so that a misspelt filter is not silently
// ignored (it would return more than was asked for).
void check_query(const httplib::Request& req, const Route& route) {
  for (const auto& [key, value] : req.params) {
    const bool known = std::find(route.query.begin(), route.query.end(), key) != route.query.end();
    const bool parameter =
        key.rfind("param.", 0) == 0 &&
        std::find(route.query.begin(), route.query.end(), "param.*") != route.query.end();
    if (!known && !parameter) {
      throw ApiError(400,
                     "Unknown query parameter",
                     "'" + key + "' is not a parameter of " + route.method + " " + route.path,
                     {{key, "unknown query parameter"}});
    }
  }
}

std::optional<std::string> text_param(const httplib::Request& req, const std::string& key) {
  if (!req.has_param(key.c_str())) return std::nullopt;
  return req.get_param_value(key.c_str());
}

std::optional<double> number_param(const httplib::Request& req, const std::string& key) {
  const std::optional<std::string> text = text_param(req, key);
  if (!text) return std::nullopt;
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(*text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text->size() || !std::isfinite(v)) {
    throw ApiError(
        400, "Invalid query parameter", key + " must be a number", {{key, "not a number"}});
  }
  return v;
}

std::optional<std::int64_t> int_param(const httplib::Request& req,
                                      const std::string& key,
                                      std::int64_t min,
                                      std::int64_t max) {
  const std::optional<std::string> text = text_param(req, key);
  if (!text) return std::nullopt;
  std::size_t used = 0;
  std::int64_t v = 0;
  try {
    v = std::stoll(*text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text->size() || text->empty() || v < min || v > max) {
    throw ApiError(
        400,
        "Invalid query parameter",
        key + " must be an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]",
        {{key, "not an integer in range"}});
  }
  return v;
}

PageRequest page_of(const httplib::Request& req) {
  PageRequest p;
  p.page_size = static_cast<int>(int_param(req, "page_size", 1, 1000).value_or(50));
  p.after_id =
      int_param(req, "page_token", 0, std::numeric_limits<std::int64_t>::max()).value_or(0);
  return p;
}

json page_json(const Page& p) {
  return {{"items", p.items},
          {"next_page_token", p.next_page_token.empty() ? json() : json(p.next_page_token)}};
}

// A query value as JSON when it parses as a number, else the text itself ("jst").
json value_of(const std::string& text) {
  json v = json::parse(text, nullptr, false);
  return v.is_number() || v.is_boolean() ? v : json(text);
}

RunFilter run_filter_of(const httplib::Request& req) {
  RunFilter f;
  f.study_id = int_param(req, "study_id", 1, std::numeric_limits<std::int64_t>::max());
  f.state = text_param(req, "state");
  if (f.state && !kRunStates.count(*f.state)) {
    throw ApiError(400,
                   "Invalid query parameter",
                   "state '" + *f.state + "' is not a run state",
                   {{"state", "one of queued, running, succeeded, failed, cancelled, dead"}});
  }
  f.outcome = text_param(req, "outcome");
  f.branch = text_param(req, "branch");
  static const std::set<std::string> kOps = {"eq", "ne", "lt", "le", "gt", "ge"};
  for (const auto& [key, value] : req.params) {
    if (key.rfind("param.", 0) != 0) continue;
    ParameterFilter p{key.substr(6), "eq", value_of(value)};
    const std::size_t dot = p.path.rfind('.');
    if (dot != std::string::npos && kOps.count(p.path.substr(dot + 1))) {
      p.op = p.path.substr(dot + 1);
      p.path.resize(dot);
    }
    try {
      check(p);
      // A path that is no key of a case would match nothing, silently.
      get_path(to_json(CaseSpec{}), p.path);
    } catch (const std::invalid_argument& e) {
      throw ApiError(400, "Invalid query parameter", e.what(), {{key, e.what()}});
    }
    f.parameters.push_back(std::move(p));
  }
  return f;
}

std::string history_csv(const std::vector<flow::StepRecord>& rows) {
  std::string out = io::history_csv_header() + "\n";
  for (const flow::StepRecord& r : rows) out += io::history_csv_row(r) + "\n";
  return out;
}

std::string sse_frame(const Event& e) {
  return "id: " + std::to_string(e.id) + "\nevent: " + e.type + "\ndata: " + dump_text(to_json(e)) +
         "\n\n";
}

// Reads the whole request body, keeping its first `limit` bytes in `body`; false if there were
// more. A multipart body is read as such (httplib insists) and kept as nothing.
bool read_body(const httplib::Request& req,
               const httplib::Response& res,
               const httplib::ContentReader& read,
               std::size_t limit,
               std::string& body) {
  bool fits = true;
  const auto keep = [&](const char* data, std::size_t size) {
    fits = fits && body.size() + size <= limit;
    if (fits) body.append(data, size);
    return true;
  };
  const bool complete = req.is_multipart_form_data()
                            ? read([](const httplib::MultipartFormData&) { return true; }, keep)
                            : read(keep);
  if (!complete) {
    // httplib has set 413 when the body is beyond even the uploads' limit.
    throw res.status == 413
        ? ApiError(413, "Payload too large", "the request body is too large")
        : ApiError(400, "Incomplete body", "the request body could not be read to its end");
  }
  return fits;
}

}  // namespace

struct HttpService::Impl {
  explicit Impl(const ServerOptions& o) : options(o) {}

  void add_routes();
  void add_snapshot_routes();
  void add_database_routes();
  void add_worker_routes();
  void register_routes();
  json openapi() const;
  json bundled_studies() const;

  ServerOptions options;
  httplib::Server http;
  std::vector<Route> routes;
  std::atomic<int> event_streams{0};
  std::atomic<std::int64_t> internal_errors{0};  // numbers the 500s' request ids
  std::atomic<bool> stopping{false};
};

void HttpService::Impl::add_routes() {
  const auto db = [this] { return std::make_unique<Db>(options.db); };
  const QueueSettings queue{options.lease_s, options.max_attempts};

  routes.push_back({"GET",
                    "/api/health",
                    "Liveness and the schema version",
                    {},
                    [db](const httplib::Request&, httplib::Response& res) {
                      auto d = db();
                      Statement s(*d, "PRAGMA user_version");
                      s.step();
                      send_json(res, {{"status", "ok"}, {"schema_version", s.int64(0)}});
                    }});
  routes.push_back(
      {"GET",
       "/api/openapi.json",
       "This API's OpenAPI 3.1 description",
       {},
       [this](const httplib::Request&, httplib::Response& res) { send_json(res, openapi()); }});
  routes.push_back({"GET",
                    "/api/bundled-studies",
                    "The study files that come with rollsim",
                    {},
                    [this](const httplib::Request&, httplib::Response& res) {
                      send_json(res, bundled_studies());
                    }});

  routes.push_back(
      {"POST",
       "/api/studies",
       "Submit a study: validated and expanded into queued runs (202); Idempotency-Key makes a "
       "retry return the same study",
       {},
       [this, db](const httplib::Request& req, httplib::Response& res) {
         Study study;
         try {
           study = expand_study_text(req.body, [&db](int id) {
             auto d = db();
             return DatabaseStore(*d).table(id);
           });
         } catch (const StudyError& e) {
           throw ApiError(422, "Invalid study", e.what(), e.problems());
         }
         // A path would be opened on the server's machine (any file it can read); the command
         // line, on the user's own, keeps them.
         for (const ExpandedRun& run : study.runs) {
           if (!run.case_json.at("steady").at("restart").get<std::string>().empty()) {
             throw ApiError(422,
                            "Invalid study",
                            "case.steady.restart: a study submitted to the service names no file "
                            "of the server; leave it empty",
                            {{"case.steady.restart", "a server path is not accepted"}});
           }
         }
         std::optional<std::string> key;
         if (req.has_header("Idempotency-Key")) key = req.get_header_value("Idempotency-Key");
         if (key && (key->empty() || key->size() > 200)) {
           throw ApiError(400,
                          "Invalid header",
                          "Idempotency-Key must have 1 to 200 characters",
                          {{"Idempotency-Key", "length"}});
         }
         auto d = db();
         StudyStore store(*d);
         const Submission s = store.submit(study, key, options.max_attempts);
         json body = *store.study(s.study_id);
         if (!s.created && body.at("spec_hash") != study.spec_hash) {
           throw ApiError(409,
                          "Idempotency key reused",
                          "the Idempotency-Key names an earlier, different study (id " +
                              std::to_string(s.study_id) + ")");
         }
         res.set_header("Location", "/api/studies/" + std::to_string(s.study_id));
         send_json(res, body, s.created ? 202 : 200);
       },
       true});
  routes.push_back({"GET",
                    "/api/studies",
                    "Studies, oldest first, with run counts by state",
                    {"page_size", "page_token"},
                    [db](const httplib::Request& req, httplib::Response& res) {
                      auto d = db();
                      send_json(res, page_json(StudyStore(*d).studies(page_of(req))));
                    }});
  routes.push_back({"GET",
                    "/api/studies/{id}",
                    "One study: its document, counts and progress",
                    {},
                    [db](const httplib::Request& req, httplib::Response& res) {
                      auto d = db();
                      const auto s = StudyStore(*d).study(id_of(req));
                      if (!s) throw ApiError(404, "Not found", "no study " + req.matches[1].str());
                      send_json(res, *s);
                    }});
  routes.push_back({"GET",
                    "/api/studies/{id}/runs",
                    "The runs of a study (filters as /api/runs)",
                    {"page_size", "page_token", "state", "outcome", "branch", "param.*"},
                    [db](const httplib::Request& req, httplib::Response& res) {
                      auto d = db();
                      StudyStore store(*d);
                      require_study(*d, req);
                      RunFilter f = run_filter_of(req);
                      f.study_id = id_of(req);
                      send_json(res, page_json(store.runs(f, page_of(req))));
                    }});
  routes.push_back({"POST",
                    "/api/studies/{id}/cancel",
                    "Cancel the study's unfinished runs",
                    {},
                    [db, queue](const httplib::Request& req, httplib::Response& res) {
                      auto d = db();
                      require_study(*d, req);
                      const int n = JobQueue(*d, queue).cancel_study(id_of(req));
                      send_json(res, {{"cancelled_runs", n}});
                    },
                    true});
  routes.push_back({"POST",
                    "/api/studies/{id}/resume",
                    "Re-queue the study's cancelled runs (finished runs are left alone)",
                    {},
                    [db, queue](const httplib::Request& req, httplib::Response& res) {
                      auto d = db();
                      require_study(*d, req);
                      const int n = JobQueue(*d, queue).resume_study(id_of(req));
                      send_json(res, {{"requeued_runs", n}});
                    },
                    true});

  routes.push_back(
      {"GET",
       "/api/runs",
       "Runs across studies; filters: study_id, state, outcome, branch, and case values as "
       "param.<case path>[.eq|.ne|.lt|.le|.gt|.ge]=value",
       {"page_size", "page_token", "study_id", "state", "outcome", "branch", "param.*"},
       [db](const httplib::Request& req, httplib::Response& res) {
         auto d = db();
         send_json(res, page_json(StudyStore(*d).runs(run_filter_of(req), page_of(req))));
       }});
  routes.push_back({"GET",
                    "/api/runs/{id}",
                    "One run: state, progress, case, attempts, and the stored steps that used "
                    "all of the case's time.inner_max_cycles",
                    {},
                    [db](const httplib::Request& req, httplib::Response& res) {
                      auto d = db();
                      auto r = StudyStore(*d).run(id_of(req));
                      if (!r) throw ApiError(404, "Not found", "no run " + req.matches[1].str());
                      (*r)["steps_at_inner_max_cycles"] = flow::steps_at_inner_max_cycles(
                          ResultStore(*d).history(id_of(req)),
                          parse_case((*r)["case"]).time.inner_max_cycles);
                      send_json(res, *r);
                    }});
  routes.push_back(
      {"GET",
       "/api/runs/{id}/history",
       "The roll history: JSON columns, or ?format=csv (history.csv's layout); after_step "
       "returns only later rows",
       {"format", "after_step"},
       [db](const httplib::Request& req, httplib::Response& res) {
         auto d = db();
         require_run(*d, req);
         const std::string format = text_param(req, "format").value_or("json");
         if (format != "json" && format != "csv") {
           throw ApiError(400,
                          "Invalid query parameter",
                          "format must be json or csv",
                          {{"format", "json or csv"}});
         }
         const std::int64_t after = int_param(req, "after_step", -1, 1 << 30).value_or(-1);
         std::vector<flow::StepRecord> rows = ResultStore(*d).history(id_of(req));
         std::erase_if(rows, [after](const flow::StepRecord& r) { return r.step <= after; });
         if (format == "csv") {
           res.set_content(history_csv(rows), "text/csv");
           return;
         }
         send_json(res, {{"run_id", id_of(req)}, {"rows", json_array(rows)}});
       }});
  routes.push_back({"GET",
                    "/api/runs/{id}/outcomes",
                    "The run's equilibrium outcomes",
                    {},
                    [db](const httplib::Request& req, httplib::Response& res) {
                      auto d = db();
                      require_run(*d, req);
                      send_json(res,
                                {{"run_id", id_of(req)},
                                 {"outcomes", json_array(ResultStore(*d).outcomes(id_of(req)))}});
                    }});
  routes.push_back(
      {"POST",
       "/api/runs/{id}/classify",
       "Recompute the run's equilibrium outcomes from its stored history",
       {},
       [db](const httplib::Request& req, httplib::Response& res) {
         auto d = db();
         const std::optional<std::string> case_text = StudyStore(*d).case_json(id_of(req));
         if (!case_text) throw ApiError(404, "Not found", "no run " + req.matches[1].str());
         ResultStore results(*d);
         const std::vector<flow::StepRecord> history = results.history(id_of(req));
         if (history.empty()) {
           throw ApiError(409, "No history", "run " + req.matches[1].str() + " has no history yet");
         }
         const std::vector<OutcomeRow> rows =
             classify_history(parse_case_text(*case_text), history, std::nullopt);
         results.replace_outcomes(id_of(req), rows);
         send_json(res, {{"run_id", id_of(req)}, {"outcomes", json_array(rows)}});
       },
       true});
  routes.push_back({"GET",
                    "/api/runs/{id}/checkpoints",
                    "The run's registered checkpoints, newest first",
                    {},
                    [db](const httplib::Request& req, httplib::Response& res) {
                      auto d = db();
                      require_run(*d, req);
                      send_json(
                          res,
                          {{"run_id", id_of(req)},
                           {"checkpoints", json_array(ResultStore(*d).checkpoints(id_of(req)))}});
                    }});
  routes.push_back({"POST",
                    "/api/runs/{id}/cancel",
                    "Cancel a queued or running run",
                    {},
                    [db, queue](const httplib::Request& req, httplib::Response& res) {
                      auto d = db();
                      require_run(*d, req);
                      if (JobQueue(*d, queue).cancel_run(id_of(req)) == 0) {
                        throw ApiError(409,
                                       "Not cancellable",
                                       "run " + req.matches[1].str() + " has already ended");
                      }
                      send_json(res, *StudyStore(*d).run(id_of(req)));
                    },
                    true});
  routes.push_back({"POST",
                    "/api/runs/{id}/requeue",
                    "Give a dead run a fresh set of attempts",
                    {},
                    [db, queue](const httplib::Request& req, httplib::Response& res) {
                      auto d = db();
                      require_run(*d, req);
                      if (JobQueue(*d, queue).requeue_dead(id_of(req)) == 0) {
                        throw ApiError(409,
                                       "Not dead",
                                       "only a dead run can be re-queued; run " +
                                           req.matches[1].str() + " is not");
                      }
                      send_json(res, *StudyStore(*d).run(id_of(req)));
                    },
                    true});

  routes.push_back(
      {"GET",
       "/api/outcomes",
       "Equilibrium outcomes across studies; filters: kind, classification, branch, study_id, "
       "state, and case values as param.<case path>[.op]=value",
       {"page_size",
        "page_token",
        "kind",
        "classification",
        "branch",
        "study_id",
        "state",
        "param.*"},
       [db](const httplib::Request& req, httplib::Response& res) {
         OutcomeFilter f;
         f.kind = text_param(req, "kind");
         f.classification = text_param(req, "classification");
         f.branch = text_param(req, "branch");
         f.run.study_id = int_param(req, "study_id", 1, std::numeric_limits<std::int64_t>::max());
         f.run.state = text_param(req, "state");
         for (ParameterFilter& p : run_filter_of(req).parameters) {
           f.run.parameters.push_back(std::move(p));
         }
         auto d = db();
         send_json(res, page_json(StudyStore(*d).outcomes(f, page_of(req))));
       }});

  routes.push_back(
      {"GET",
       "/api/events",
       "Events after an id (polling; the same data as the stream)",
       {"after", "limit", "study_id", "run_id"},
       [db](const httplib::Request& req, httplib::Response& res) {
         const std::int64_t after =
             int_param(req, "after", 0, std::numeric_limits<std::int64_t>::max()).value_or(0);
         const int limit = static_cast<int>(int_param(req, "limit", 1, 1000).value_or(200));
         auto d = db();
         json items = json::array();
         std::int64_t last = after;
         for (const Event& e :
              events_after(*d,
                           after,
                           limit,
                           int_param(req, "study_id", 1, std::numeric_limits<std::int64_t>::max()),
                           int_param(req, "run_id", 1, std::numeric_limits<std::int64_t>::max()))) {
           items.push_back(to_json(e));
           last = e.id;
         }
         send_json(res, {{"events", items}, {"last_event_id", last}});
       }});
  routes.push_back(
      {"GET",
       "/api/events/stream",
       "Server-Sent Events with id: from the event sequence; Last-Event-ID (or after) replays",
       {"after", "study_id", "run_id"},
       [this](const httplib::Request& req, httplib::Response& res) {
         std::int64_t after =
             int_param(req, "after", 0, std::numeric_limits<std::int64_t>::max()).value_or(0);
         if (req.has_header("Last-Event-ID")) {
           try {
             after = std::stoll(req.get_header_value("Last-Event-ID"));
           } catch (const std::exception&) {
             throw ApiError(400,
                            "Invalid header",
                            "Last-Event-ID must be an event id",
                            {{"Last-Event-ID", "not an integer"}});
           }
         }
         const auto study_id =
             int_param(req, "study_id", 1, std::numeric_limits<std::int64_t>::max());
         const auto run_id = int_param(req, "run_id", 1, std::numeric_limits<std::int64_t>::max());
         if (++event_streams > options.max_event_streams) {
           --event_streams;
           throw ApiError(503,
                          "Too many event streams",
                          "at most " + std::to_string(options.max_event_streams) +
                              " clients may stream events at once; poll /api/events instead");
         }
         auto d = std::make_shared<Db>(options.db);
         auto last = std::make_shared<std::int64_t>(after);
         res.set_header("Cache-Control", "no-cache");
         res.set_chunked_content_provider(
             "text/event-stream",
             [this, d, last, study_id, run_id](std::size_t, httplib::DataSink& sink) {
               using namespace std::chrono;
               const auto start = steady_clock::now();
               while (!stopping && steady_clock::now() - start < seconds(15)) {
                 std::vector<Event> events;
                 try {
                   events = events_after(*d, *last, 100, study_id, run_id);
                 } catch (const std::exception& e) {
                   // Past the handler, where an exception would end the process: the stream
                   // ends instead, and the client reconnects with Last-Event-ID.
                   std::fprintf(stderr, "server: event stream ended: %s\n", e.what());
                   return false;
                 }
                 if (!events.empty()) {
                   std::string frames;
                   for (const Event& e : events) frames += sse_frame(e);
                   *last = events.back().id;
                   return sink.write(frames.data(), frames.size());
                 }
                 std::this_thread::sleep_for(milliseconds(250));
               }
               if (stopping) {
                 sink.done();
                 return true;
               }
               static const std::string kKeepAlive = ": keep-alive\n\n";
               return sink.write(kKeepAlive.data(), kKeepAlive.size());
             },
             [this](bool) { --event_streams; });
       }});
}

// The surface C_p snapshots that the worker writes into the run's directory (read by
// surface_snapshots.cpp): the data route has the snapshot in a query, not in the path, so that
// every documented path is a concrete GET once {id} is filled in.
void HttpService::Impl::add_snapshot_routes() {
  const auto db = [this] { return std::make_unique<Db>(options.db); };
  const auto snapshots_of = [this](const httplib::Request& req) {
    return list_snapshots(options.data + "/runs/" + std::to_string(id_of(req)));
  };
  routes.push_back(
      {"GET",
       "/api/runs/{id}/snapshots",
       "The run's surface C_p snapshots, tau ascending",
       {},
       [db, snapshots_of](const httplib::Request& req, httplib::Response& res) {
         auto d = db();
         require_run(*d, req);
         json items = json::array();
         for (const SnapshotFile& s : snapshots_of(req)) {
           items.push_back(
               {{"tau", s.tau}, {"file", std::filesystem::path(s.path).filename().string()}});
         }
         send_json(res, {{"run_id", id_of(req)}, {"snapshots", items}});
       }});
  routes.push_back(
      {"GET",
       "/api/runs/{id}/surface-cp",
       "The upper-surface C_p over the planform from the run's snapshot at tau (default the "
       "latest); snapshot is null while the run has none",
       {"tau"},
       [db, snapshots_of](const httplib::Request& req, httplib::Response& res) {
         auto d = db();
         require_run(*d, req);
         const std::optional<double> tau = number_param(req, "tau");
         const std::optional<SnapshotFile> snapshot = find_snapshot(snapshots_of(req), tau);
         if (!snapshot && tau) {
           throw ApiError(404,
                          "Not found",
                          "run " + std::to_string(id_of(req)) + " has no snapshot at tau " +
                              json(*tau).dump() + " (see its /snapshots)");
         }
         send_json(res,
                   {{"run_id", id_of(req)},
                    {"snapshot", snapshot ? surface_cp_json(*snapshot) : json()}});
       }});
}

namespace {

constexpr std::string_view kLeaseHeader = "X-Lease-Token";
constexpr std::string_view kShaHeader = "X-Content-SHA256";

// A worker route's body: a JSON object with no member but `known`.
json body_object(const httplib::Request& req, std::initializer_list<std::string_view> known) {
  json body;
  try {
    body = parse_json_text(req.body);
  } catch (const std::exception& e) {
    throw ApiError(
        400, "Invalid JSON", std::string("the request body: ") + e.what(), {{"", "not JSON"}});
  }
  if (!body.is_object()) {
    throw ApiError(
        422, "Invalid body", "the request body must be a JSON object", {{"", "not an object"}});
  }
  for (const auto& [key, value] : body.items()) {
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      throw ApiError(422, "Invalid body", key + ": not a member of this body", {{key, "unknown"}});
    }
  }
  return body;
}

std::string string_member(const json& body, const std::string& key, std::size_t max_size) {
  const auto it = body.find(key);
  if (it == body.end() || !it->is_string() || it->get<std::string>().empty() ||
      it->get<std::string>().size() > max_size) {
    throw ApiError(422,
                   "Invalid body",
                   key + ": must be a string of 1 to " + std::to_string(max_size) + " characters",
                   {{key, "not a string of the right length"}});
  }
  return it->get<std::string>();
}

// The lease of a worker route: the run of its path, the token of its body.
Lease lease_of(const httplib::Request& req, const json& body) {
  return {id_of(req), string_member(body, "lease_token", 200)};
}

ApiError lease_lost(const Lease& lease) {
  return ApiError(409,
                  "Lease lost",
                  "run " + std::to_string(lease.run_id) +
                      " is not held under this lease: it expired, was cancelled or belongs to "
                      "another worker now");
}

// The attempt of `lease` has already ended with `result`: the request is the retry of one whose
// answer was lost, and succeeds again rather than report a lost lease.
bool attempt_ended(Db& db, const Lease& lease, std::string_view result) {
  Statement s(db, "SELECT 1 FROM attempts WHERE run_id = ? AND lease_token = ? AND result = ?");
  s.bind(1, lease.run_id).bind(2, lease.token).bind(3, result);
  return s.step();
}

// A body member that from_json refuses is the client's mistake, named by its path.
template <class T>
void read_member(const json& j, T& value, const std::string& at) {
  try {
    from_json(j, value, at);
  } catch (const JsonFieldError& e) {
    throw ApiError(422, "Invalid body", e.what(), {{e.path(), e.detail()}});
  }
}

bool is_sha256_hex(const std::string& text) {
  return text.size() == 64 && std::all_of(text.begin(), text.end(), [](char c) {
           return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
         });
}

// Directories made for an upload, their entries made durable like the file's own.
void make_directories(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> made;
  for (std::filesystem::path d = dir; !std::filesystem::exists(d); d = d.parent_path()) {
    made.push_back(d);
  }
  std::filesystem::create_directories(dir);
  for (const std::filesystem::path& d : made) io::fsync_directory(d.parent_path().string());
}

// The checkpoint files being uploaded: a retry that overtakes its original waits for it, as both
// would write the same temporary file.
struct Uploads {
  std::mutex mutex;
  std::condition_variable done;
  std::set<std::string> paths;
};

class UploadSlot {
 public:
  UploadSlot(Uploads& uploads, std::string path) : uploads_(uploads), path_(std::move(path)) {
    std::unique_lock lock(uploads_.mutex);
    uploads_.done.wait(lock, [this] { return !uploads_.paths.count(path_); });
    uploads_.paths.insert(path_);
  }
  ~UploadSlot() {
    {
      std::lock_guard lock(uploads_.mutex);
      uploads_.paths.erase(path_);
    }
    uploads_.done.notify_all();
  }
  UploadSlot(const UploadSlot&) = delete;
  UploadSlot& operator=(const UploadSlot&) = delete;

 private:
  Uploads& uploads_;
  std::string path_;
};

// The lease of an upload, whose body is the file: the token is in its header.
Lease upload_lease(const httplib::Request& req) {
  const Lease lease{id_of(req), req.get_header_value(std::string(kLeaseHeader).c_str())};
  if (lease.token.empty()) {
    throw ApiError(400,
                   "Missing header",
                   std::string(kLeaseHeader) + ": the lease token is required",
                   {{std::string(kLeaseHeader), "required"}});
  }
  return lease;
}

std::string upload_sha256(const httplib::Request& req) {
  const std::string sha = req.get_header_value(std::string(kShaHeader).c_str());
  if (!is_sha256_hex(sha)) {
    throw ApiError(400,
                   "Invalid header",
                   std::string(kShaHeader) + ": must be 64 lower-case hex digits",
                   {{std::string(kShaHeader), "not a SHA-256"}});
  }
  return sha;
}

// An upload's body written to `path` atomically, its SHA-256 checked; returns its bytes.
std::int64_t receive_file(httplib::Response& res,
                          const httplib::ContentReader& read,
                          const std::string& path,
                          const std::string& sha,
                          Uploads& uploads,
                          std::int64_t limit) {
  make_directories(std::filesystem::path(path).parent_path());
  const UploadSlot slot(uploads, path);
  std::int64_t bytes = 0;
  io::write_atomically(path, [&](const std::string& temporary) {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    const bool complete = read([&](const char* data, std::size_t size) {
      out.write(data, static_cast<std::streamsize>(size));
      bytes += static_cast<std::int64_t>(size);
      return static_cast<bool>(out);
    });
    out.close();
    if (!out) throw std::runtime_error(temporary + ": cannot write the upload");
    if (!complete) {
      throw res.status == 413
          ? ApiError(413,
                     "Payload too large",
                     "an upload may have at most " + std::to_string(limit) + " bytes")
          : ApiError(400, "Incomplete body", "the upload ended before its Content-Length");
    }
    if (io::sha256_file_hex(temporary) != sha) {
      throw ApiError(422,
                     "Checksum mismatch",
                     "the body's SHA-256 is not the one in " + std::string(kShaHeader),
                     {{std::string(kShaHeader), "does not match the body"}});
    }
  });
  return bytes;
}

}  // namespace

void HttpService::Impl::add_database_routes() {
  const auto db = [this] { return std::make_unique<Db>(options.db); };
  const auto database_of = [](Db& d, const httplib::Request& req) {
    std::optional<json> database = DatabaseStore(d).database(id_of(req));
    if (!database) throw ApiError(404, "Not found", "no database " + req.matches[1].str());
    return *database;
  };
  routes.push_back({"GET",
                    "/api/databases",
                    "The aerodynamic databases that database runs have built, oldest first",
                    {},
                    [db](const httplib::Request&, httplib::Response& res) {
                      auto d = db();
                      send_json(res, {{"databases", DatabaseStore(*d).list()}});
                    }});
  routes.push_back(
      {"GET",
       "/api/databases/{id}",
       "One database: its level-2 table (a case's model.table; a study names it by "
       "model.database), roll damping, the static hysteresis of its sweeps and its points",
       {},
       [db, database_of](const httplib::Request& req, httplib::Response& res) {
         auto d = db();
         send_json(res, database_of(*d, req));
       }});
  routes.push_back(
      {"GET",
       "/api/databases/{id}/equilibria",
       "The static roll equilibria of the database's table at the elevon deflection delta_deg "
       "(default 0): the zeros of C_l + C_ldelta delta on the up, down and outward branches, with "
       "their slopes and stability",
       {"delta_deg", "tolerance"},
       [db, database_of](const httplib::Request& req, httplib::Response& res) {
         auto d = db();
         const json database = database_of(*d, req);
         const double delta = number_param(req, "delta_deg").value_or(0.0);
         const double tolerance =
             number_param(req, "tolerance").value_or(kReportedHysteresisTolerance);
         if (delta < -10.0 || delta > 10.0) {
           throw ApiError(400,
                          "Invalid query parameter",
                          "delta_deg must be in [-10, 10]",
                          {{"delta_deg", "out of range"}});
         }
         if (tolerance < 0.0) {
           throw ApiError(400,
                          "Invalid query parameter",
                          "tolerance must be >= 0",
                          {{"tolerance", "out of range"}});
         }
         send_json(res,
                   {{"database", id_of(req)},
                    {"delta_deg", delta},
                    {"tolerance", tolerance},
                    {"hysteresis", hysteresis_json(database["table"], tolerance)},
                    {"equilibria", equilibria_json(database["table"], delta, tolerance)}});
       }});
  routes.push_back({"GET",
                    "/api/runs/{id}/points",
                    "A database run's steady points so far, in the order computed",
                    {},
                    [db](const httplib::Request& req, httplib::Response& res) {
                      auto d = db();
                      require_run(*d, req);
                      json points = json::array();
                      for (const DatabasePointRow& p :
                           ResultStore(*d).database_points(id_of(req))) {
                        points.push_back(to_json(p));
                      }
                      send_json(res, {{"run_id", id_of(req)}, {"points", points}});
                    }});
}

// The routes of a worker on another machine (rollsim-worker --server): the same JobQueue and
// ResultStore calls as a local worker's, so the fencing is the same code. Lease routes carry
// the lease token in the body (the checkpoint upload, whose body is the file, in X-Lease-Token)
// and answer 409 once the lease is gone. The checkpoint files travel through the server: a
// remote worker uploads each before the report that registers it, with the server's path, and
// downloads the one it resumes from.
void HttpService::Impl::add_worker_routes() {
  const auto db = [this] { return std::make_unique<Db>(options.db); };
  const QueueSettings queue{options.lease_s, options.max_attempts};
  // Absolute, as the local workers register theirs: whoever reads the registration.
  const auto run_dir = [this](std::int64_t run_id) {
    return std::filesystem::absolute(options.data) / "runs" / std::to_string(run_id);
  };
  const auto checkpoint_path = [run_dir](std::int64_t run_id, int step) {
    return (run_dir(run_id) / "checkpoints" / checkpoint_file_name(step)).string();
  };
  const auto uploads = std::make_shared<Uploads>();

  routes.push_back({"GET",
                    "/api/worker/settings",
                    "What a remote worker needs to know of this server: its lease [s] and the "
                    "body limits [bytes]; also checks the worker's token",
                    {},
                    [this](const httplib::Request&, httplib::Response& res) {
                      send_json(res,
                                {{"lease_s", options.lease_s},
                                 {"max_attempts", options.max_attempts},
                                 {"body_limit", options.body_limit},
                                 {"checkpoint_limit", options.checkpoint_limit}});
                    },
                    true});
  routes.push_back(
      {"POST",
       "/api/worker/claim",
       "Claim the oldest queued run under a new lease: {\"worker\": name} -> the claim (200), "
       "or 204 when the queue is empty",
       {},
       [db, queue](const httplib::Request& req, httplib::Response& res) {
         const json body = body_object(req, {"worker"});
         const std::string worker = string_member(body, "worker", 200);
         auto d = db();
         const std::optional<Claim> c = JobQueue(*d, queue).claim(worker);
         if (!c) {
           res.status = 204;
           return;
         }
         send_json(res,
                   {{"run_id", c->lease.run_id},
                    {"lease_token", c->lease.token},
                    {"case", json::parse(c->case_json)},
                    {"fingerprint", c->fingerprint},
                    {"engine", c->engine},
                    {"attempts", c->attempts}});
       },
       true});
  routes.push_back({"POST",
                    "/api/runs/{id}/lease/heartbeat",
                    "Extend the lease: {\"lease_token\"} -> 204, 409 once it is lost",
                    {},
                    [db, queue](const httplib::Request& req, httplib::Response& res) {
                      const Lease lease = lease_of(req, body_object(req, {"lease_token"}));
                      auto d = db();
                      require_run(*d, req);
                      if (!JobQueue(*d, queue).heartbeat(lease)) throw lease_lost(lease);
                      res.status = 204;
                    },
                    true});
  routes.push_back(
      {"POST",
       "/api/runs/{id}/lease/release",
       "Give the run back to the queue without spending an attempt (the worker stops): "
       "{\"lease_token\"} -> 204",
       {},
       [db, queue](const httplib::Request& req, httplib::Response& res) {
         const Lease lease = lease_of(req, body_object(req, {"lease_token"}));
         auto d = db();
         require_run(*d, req);
         if (!JobQueue(*d, queue).release(lease) && !attempt_ended(*d, lease, "released")) {
           throw lease_lost(lease);
         }
         res.status = 204;
       },
       true});
  routes.push_back(
      {"POST",
       "/api/runs/{id}/lease/fail",
       "End the attempt with an error: {\"lease_token\", \"scope\": \"attempt\" (an "
       "infrastructure failure: queued again or dead) | \"run\" (the run cannot run: failed), "
       "\"error\"} -> 204",
       {},
       [db, queue](const httplib::Request& req, httplib::Response& res) {
         const json body = body_object(req, {"lease_token", "scope", "error"});
         const Lease lease = lease_of(req, body);
         const std::string scope = string_member(body, "scope", 20);
         const std::string error = string_member(body, "error", 4000);
         if (scope != "attempt" && scope != "run") {
           throw ApiError(
               422, "Invalid body", "scope: must be attempt or run", {{"scope", "attempt or run"}});
         }
         auto d = db();
         require_run(*d, req);
         JobQueue q(*d, queue);
         const bool done =
             scope == "attempt" ? q.fail_attempt(lease, error) : q.fail_run(lease, error);
         if (!done && !attempt_ended(*d, lease, scope == "attempt" ? "error" : "failed")) {
           throw lease_lost(lease);
         }
         res.status = 204;
       },
       true});
  routes.push_back(
      {"POST",
       "/api/runs/{id}/lease/discard-after",
       "Discard the history and checkpoint registrations beyond the step the run resumes from: "
       "{\"lease_token\", \"step\": -1 (none) or the step} -> 204",
       {},
       [db](const httplib::Request& req, httplib::Response& res) {
         const json body = body_object(req, {"lease_token", "step"});
         const Lease lease = lease_of(req, body);
         const auto step = body.find("step");
         if (step == body.end() || !step->is_number_integer() || step->get<std::int64_t>() < -1 ||
             step->get<std::int64_t>() > std::numeric_limits<int>::max()) {
           throw ApiError(
               422, "Invalid body", "step: must be an integer >= -1", {{"step", "not a step"}});
         }
         auto d = db();
         require_run(*d, req);
         if (!ResultStore(*d).discard_after(lease, step->get<int>())) throw lease_lost(lease);
         res.status = 204;
       },
       true});
  routes.push_back(
      {"POST",
       "/api/runs/{id}/lease/report",
       "History rows (as in /history), a database run's points (as in /points), the "
       "registration of a checkpoint uploaded before, and progress: {\"lease_token\", \"rows\", "
       "\"points\", \"checkpoint\", \"checkpoint_steps_on_disk\", \"eta_s\"} -> 204; a retry "
       "of an applied report changes nothing and is 204 too",
       {},
       [this, db, run_dir, checkpoint_path](const httplib::Request& req, httplib::Response& res) {
         json body = body_object(
             req,
             {"lease_token", "rows", "points", "checkpoint", "checkpoint_steps_on_disk", "eta_s"});
         const Lease lease = lease_of(req, body);
         body.erase("lease_token");
         ProgressReport report;
         read_member(body, report, "");
         auto d = db();
         require_run(*d, req);
         // A stale worker learns that first, whatever else is wrong with its report.
         if (!lease_holds(*d, lease)) throw lease_lost(lease);
         if (report.checkpoint) {
           // Only a file that this server holds and has verified is registered: a path from
           // the worker's machine would mean nothing here.
           const CheckpointRow& c = *report.checkpoint;
           const std::string expected = checkpoint_path(lease.run_id, c.step);
           if (c.path != expected) {
             throw ApiError(422,
                            "Invalid body",
                            "checkpoint.path: must be the server's path of the upload, " + expected,
                            {{"checkpoint.path", "not the uploaded file's path"}});
           }
           if (!std::filesystem::exists(expected) ||
               std::filesystem::file_size(expected) != static_cast<std::uintmax_t>(c.bytes) ||
               io::sha256_file_hex(expected) != c.sha256) {
             throw ApiError(422,
                            "Invalid body",
                            "checkpoint: no upload of step " + std::to_string(c.step) +
                                " with these bytes and this SHA-256",
                            {{"checkpoint", "not uploaded"}});
           }
         }
         ResultStore results(*d);
         try {
           if (!results.report_retryable(lease, report, options.lease_s)) throw lease_lost(lease);
         } catch (const HistoryConflict& e) {
           throw ApiError(
               422,
               "History conflict",
               e.what(),
               {{"rows[" + std::to_string(e.index()) + "]", "differs from the stored row"}});
         }
         if (report.checkpoint) {
           // Files whose registration is gone (older generations, a discarded continuation)
           // are not kept, as CheckpointStore keeps none on a worker's disk. By name: a local
           // worker may have registered the same file under another spelling of its path.
           std::set<std::string> registered;
           for (const CheckpointRow& c : results.checkpoints(lease.run_id)) {
             registered.insert(checkpoint_file_name(c.step));
           }
           for (const std::string& file : io::CheckpointStore(run_dir(lease.run_id)).list()) {
             if (!registered.count(std::filesystem::path(file).filename().string())) {
               std::filesystem::remove(file);
             }
           }
         }
         res.status = 204;
       },
       true});
  routes.push_back(
      {"POST",
       "/api/runs/{id}/lease/complete",
       "The run's end: {\"lease_token\", \"outcomes\": [as in /outcomes]} -> 204; the run "
       "succeeded",
       {},
       [db](const httplib::Request& req, httplib::Response& res) {
         const json body = body_object(req, {"lease_token", "outcomes"});
         const Lease lease = lease_of(req, body);
         const auto items = body.find("outcomes");
         if (items == body.end() || !items->is_array()) {
           throw ApiError(
               422, "Invalid body", "outcomes: must be an array", {{"outcomes", "not an array"}});
         }
         std::vector<OutcomeRow> outcomes(items->size());
         for (std::size_t i = 0; i < outcomes.size(); ++i) {
           read_member((*items)[i], outcomes[i], "outcomes[" + std::to_string(i) + "]");
         }
         auto d = db();
         require_run(*d, req);
         if (!ResultStore(*d).complete(lease, outcomes) && !attempt_ended(*d, lease, "succeeded")) {
           throw lease_lost(lease);
         }
         res.status = 204;
       },
       true});
  routes.push_back(
      {"PUT",
       "/api/runs/{id}/lease/checkpoint",
       "Upload the checkpoint file of ?step=N (body: its bytes; headers X-Lease-Token and "
       "X-Content-SHA256, hex) -> 201 {path}: the path its report registers",
       {"step"},
       nullptr,
       true,
       [this, db, checkpoint_path, uploads](const httplib::Request& req,
                                            httplib::Response& res,
                                            const httplib::ContentReader& read) {
         const std::optional<std::int64_t> step =
             int_param(req, "step", 0, std::numeric_limits<int>::max());
         if (!step) {
           throw ApiError(400,
                          "Missing query parameter",
                          "step: the checkpoint's step is required",
                          {{"step", "required"}});
         }
         const Lease lease = upload_lease(req);
         const std::string sha = upload_sha256(req);
         auto d = db();
         require_run(*d, req);
         // Before the body is taken, so that a stale worker's file is not written (its body is
         // read and dropped); the fencing that counts is the report's.
         if (!lease_holds(*d, lease)) throw lease_lost(lease);
         const std::string path = checkpoint_path(lease.run_id, static_cast<int>(*step));
         const std::int64_t bytes =
             receive_file(res, read, path, sha, *uploads, options.checkpoint_limit);
         send_json(res,
                   {{"run_id", lease.run_id},
                    {"step", *step},
                    {"path", path},
                    {"sha256", sha},
                    {"bytes", bytes}},
                   201);
       }});
  routes.push_back(
      {"PUT",
       "/api/runs/{id}/lease/database",
       "End a database run with its database file (body: its bytes; headers X-Lease-Token and "
       "X-Content-SHA256) -> 201 {database}: the id it is stored under",
       {},
       nullptr,
       true,
       [this, db, run_dir, uploads](const httplib::Request& req,
                                    httplib::Response& res,
                                    const httplib::ContentReader& read) {
         const Lease lease = upload_lease(req);
         const std::string sha = upload_sha256(req);
         auto d = db();
         require_run(*d, req);
         if (!lease_holds(*d, lease)) throw lease_lost(lease);
         const std::string path = (run_dir(lease.run_id) / "database.h5").string();
         receive_file(res, read, path, sha, *uploads, options.checkpoint_limit);
         flow::AeroDatabase database;
         try {
           database = io::read_aero_database(path).database;
           flow::table_of(database);  // complete: every point and the damping
         } catch (const std::exception& e) {
           throw ApiError(422, "Invalid database", std::string("the file is refused: ") + e.what());
         }
         const std::optional<std::int64_t> id =
             ResultStore(*d).complete_database(lease, database, path, sha);
         if (!id) throw lease_lost(lease);
         send_json(res, {{"run_id", lease.run_id}, {"database", *id}, {"path", path}}, 201);
       }});
  routes.push_back(
      {"GET",
       "/api/runs/{id}/checkpoints/{step}/file",
       "Download a registered checkpoint file (application/x-hdf5), for a remote worker's resume",
       {},
       [db](const httplib::Request& req, httplib::Response& res) {
         auto d = db();
         require_run(*d, req);
         const std::string step_text = req.matches[2].str();
         const std::vector<CheckpointRow> rows = ResultStore(*d).checkpoints(id_of(req));
         const auto row = std::find_if(rows.begin(), rows.end(), [&](const CheckpointRow& c) {
           return std::to_string(c.step) == step_text;
         });
         if (row == rows.end() || !std::filesystem::exists(row->path)) {
           throw ApiError(404,
                          "Not found",
                          "run " + std::to_string(id_of(req)) + " has no checkpoint file of step " +
                              step_text.substr(0, 12));
         }
         auto file = std::make_shared<std::ifstream>(row->path, std::ios::binary);
         res.set_content_provider(
             std::filesystem::file_size(row->path),
             "application/x-hdf5",
             [file](std::size_t offset, std::size_t length, httplib::DataSink& sink) {
               std::vector<char> buffer(std::min<std::size_t>(length, 1 << 16));
               file->seekg(static_cast<std::streamoff>(offset));
               file->read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
               return static_cast<bool>(*file) && sink.write(buffer.data(), buffer.size());
             });
       },
       true});
}

json HttpService::Impl::openapi() const {
  json paths = json::object();
  for (const Route& r : routes) {
    json op = {
        {"summary", r.summary},
        {"responses",
         {{"200", {{"description", "OK"}}},
          {"4XX",
           {{"description", "Problem details (RFC 9457)"},
            {"content", {{"application/problem+json", {{"schema", {{"type", "object"}}}}}}}}}}}};
    json parameters = json::array();
    static const std::regex kPathParameter(R"(\{([a-z_]+)\})");
    for (auto p = std::sregex_iterator(r.path.begin(), r.path.end(), kPathParameter);
         p != std::sregex_iterator();
         ++p) {
      parameters.push_back({{"name", (*p)[1].str()},
                            {"in", "path"},
                            {"required", true},
                            {"schema", {{"type", "integer"}}}});
    }
    for (const std::string& q : r.query) {
      parameters.push_back({{"name", q}, {"in", "query"}, {"schema", {{"type", "string"}}}});
    }
    if (!parameters.empty()) op["parameters"] = parameters;
    if (r.writes && !options.token.empty())
      op["security"] = json::array({{{"bearer", json::array()}}});
    std::string method = r.method;
    std::transform(method.begin(), method.end(), method.begin(), ::tolower);
    paths[r.path][method] = op;
  }
  return {{"openapi", "3.1.0"},
          {"info", {{"title", "rollsim study service"}, {"version", ROLLSIM_VERSION}}},
          {"paths", paths},
          {"components",
           {{"securitySchemes", {{"bearer", {{"type", "http"}, {"scheme", "bearer"}}}}}}}};
}

json HttpService::Impl::bundled_studies() const {
  json items = json::array();
  if (options.studies_dir.empty() || !std::filesystem::is_directory(options.studies_dir)) {
    return {{"studies", items}};
  }
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(options.studies_dir)) {
    if (entry.is_regular_file() && entry.path().extension() == ".json") {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    std::ifstream in(f);
    std::stringstream text;
    text << in.rdbuf();
    const json document = json::parse(text.str(), nullptr, false);
    if (document.is_discarded()) continue;
    items.push_back({{"file", f.filename().string()}, {"document", document}});
  }
  return {{"studies", items}};
}

void HttpService::Impl::register_routes() {
  for (const Route& route : routes) {
    const auto admit = [this, route](const httplib::Request& req, httplib::Response& res) {
      if (route.writes && !options.token.empty() &&
          !bearer_matches(req.get_header_value("Authorization"), options.token)) {
        res.set_header("WWW-Authenticate", "Bearer");
        throw ApiError(401, "Unauthorized", "this server requires a bearer token for writes");
      }
      check_query(req, route);
    };
    const std::string pattern = pattern_of(route.path);
    if (route.method == "GET") {
      http.Get(pattern, [admit, route](const httplib::Request& req, httplib::Response& res) {
        admit(req, res);
        route.handler(req, res);
      });
    } else if (route.upload) {
      // A request refused before the route reads its body still has the body read (and
      // dropped): the client sends it all before it reads the answer, and would otherwise
      // find the connection reset instead of the answer.
      http.Put(
          pattern,
          [admit, route](const httplib::Request& req,
                         httplib::Response& res,
                         const httplib::ContentReader& read) {
            bool body_read = false;
            const httplib::ContentReader tracked(
                [&](httplib::ContentReceiver receiver) {
                  body_read = true;
                  return read(std::move(receiver));
                },
                [&](httplib::MultipartContentHeader header, httplib::ContentReceiver receiver) {
                  body_read = true;
                  return read(std::move(header), std::move(receiver));
                });
            try {
              admit(req, res);
              route.upload(req, res, tracked);
            } catch (...) {
              std::string dropped;
              if (!body_read) read_body(req, res, read, 0, dropped);
              throw;
            }
          });
    } else {
      // httplib's one body limit is the uploads'; here the body is kept up to body_limit and
      // the rest read and dropped, so that an oversized body costs no memory and still gets
      // its 413.
      http.Post(pattern,
                [this, admit, route](const httplib::Request& req,
                                     httplib::Response& res,
                                     const httplib::ContentReader& read) {
                  httplib::Request with_body = req;
                  const bool fits = read_body(req, res, read, options.body_limit, with_body.body);
                  admit(with_body, res);
                  if (!fits) {
                    throw ApiError(413,
                                   "Payload too large",
                                   "a request body may have at most " +
                                       std::to_string(options.body_limit) + " bytes");
                  }
                  require_utf8(with_body.body, "body");
                  route.handler(with_body, res);
                });
    }
  }
  // Before the page's files and the routes, and before any body is read: a refused request's
  // answer says Connection: close, since the body it may still send would be read as the next
  // request (httplib itself keeps the connection until its read time-out).
  http.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    try {
      require_path(req.path);
      for (const auto& [key, value] : req.params) {
        require_utf8(key, "query");
        require_utf8(value, key);
      }
      for (const auto& [name, value] : req.headers) {
        require_utf8(name, "header");
        require_utf8(value, name);
      }
      if (req.has_header("Content-Length")) {
        if (req.has_header("Transfer-Encoding")) {
          throw ApiError(400,
                         "Invalid header",
                         "Content-Length and Transfer-Encoding together are ambiguous",
                         {{"Content-Length", "with Transfer-Encoding"}});
        }
        std::vector<std::string> lengths;
        for (std::size_t n = 0; n < req.get_header_value_count("Content-Length"); ++n) {
          lengths.push_back(req.get_header_value("Content-Length", n));
        }
        content_length(lengths, options.checkpoint_limit);
      }
      return httplib::Server::HandlerResponse::Unhandled;
    } catch (const ApiError& e) {
      res.set_header("Connection", "close");
      send_problem(res, e);
      return httplib::Server::HandlerResponse::Handled;
    }
  });
  // Whatever a handler throws ends as problem details; an unexpected failure is a 500 whose
  // request id is in the log with the message.
  http.set_exception_handler(
      [this](const httplib::Request& req, httplib::Response& res, std::exception_ptr ep) {
        const auto internal = [&](const std::string& what) {
          const std::int64_t id = ++internal_errors;
          std::fprintf(stderr,
                       "server: request %lld (%s %s) failed: %s\n",
                       static_cast<long long>(id),
                       req.method.c_str(),
                       dump_text(json(req.path)).c_str(),
                       what.c_str());
          send_problem(res, ApiError(500, "Internal error", what), id);
        };
        try {
          std::rethrow_exception(ep);
        } catch (const ApiError& e) {
          send_problem(res, e);
        } catch (const std::exception& e) {
          internal(e.what());
        } catch (...) {
          internal("an exception that is not a std::exception");
        }
      });
  http.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty() || req.path.rfind("/api/", 0) != 0) return;
    if (res.status == 404) {
      send_problem(res, ApiError(404, "Not found", "no such resource"));
    } else if (res.status == 413) {
      send_problem(res, ApiError(413, "Payload too large", "the request body is too large"));
    }
  });
  if (!options.web_dir.empty() && std::filesystem::is_directory(options.web_dir)) {
    http.set_mount_point("/", options.web_dir);
  }
  http.set_payload_max_length(options.checkpoint_limit);
  // Event streams hold their thread: the pool must outnumber them.
  const int threads = options.max_event_streams + 8;
  http.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
}

HttpService::HttpService(const ServerOptions& options) : impl_(std::make_unique<Impl>(options)) {
  impl_->options.validate();
  impl_->add_routes();
  impl_->add_snapshot_routes();
  impl_->add_database_routes();
  impl_->add_worker_routes();
  impl_->register_routes();
}

HttpService::~HttpService() = default;

int HttpService::bind() {
  const int port = impl_->options.port == 0
                       ? impl_->http.bind_to_any_port(impl_->options.bind)
                       : (impl_->http.bind_to_port(impl_->options.bind, impl_->options.port)
                              ? impl_->options.port
                              : -1);
  if (port <= 0) {
    throw std::runtime_error("cannot listen on " + impl_->options.bind + ":" +
                             std::to_string(impl_->options.port));
  }
  return port;
}

void HttpService::listen() { impl_->http.listen_after_bind(); }

void HttpService::stop() {
  impl_->stopping = true;
  impl_->http.stop();
}

}  // namespace rollsim::server
