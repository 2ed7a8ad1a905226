// SPDX-License-Identifier: MIT
// Runs across studies and one run: its state, history, checkpoints and surface C_p snapshots,
// cancel and requeue.
#include "http/routes/runs.hpp"

#include <filesystem>
#include <set>

#include "case/case_json.hpp"
#include "http/pagination.hpp"
#include "http/problem_details.hpp"
#include "http/request_params.hpp"
#include "http/routes/routes.hpp"
#include "http/surface_snapshots.hpp"
#include "io/history_file.hpp"
#include "store/job_queue.hpp"
#include "store/result_store.hpp"

namespace rollsim::server {
namespace {

using json = nlohmann::json;

const std::set<std::string> kRunStates = {
    "queued", "running", "succeeded", "failed", "cancelled", "dead"};

// A query value as JSON when it parses as a number, else the text itself ("jst").
json value_of(const std::string& text) {
  json v = json::parse(text, nullptr, false);
  return v.is_number() || v.is_boolean() ? v : json(text);
}

std::string history_csv(const std::vector<flow::StepRecord>& rows) {
  std::string out = io::history_csv_header() + "\n";
  for (const flow::StepRecord& r : rows) out += io::history_csv_row(r) + "\n";
  return out;
}

// The surface C_p snapshots that the worker writes into the run's directory (read by
// surface_snapshots.cpp): the data route has the snapshot in a query, not in the path, so that
// every documented path is a concrete GET once {id} is filled in.
void add_snapshot_routes(RouteTable& routes, const RouteContext& context) {
  const auto snapshots_of = [context](const httplib::Request& req) {
    return list_snapshots(context.options.data + "/runs/" + std::to_string(id_of(req)));
  };
  routes.push_back(
      {"GET",
       "/api/runs/{id}/snapshots",
       "The run's surface C_p snapshots, tau ascending",
       {},
       [context, snapshots_of](const httplib::Request& req, httplib::Response& res) {
         auto d = context.db();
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
       [context, snapshots_of](const httplib::Request& req, httplib::Response& res) {
         auto d = context.db();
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

}  // namespace

void require_run(Db& db, const httplib::Request& req) {
  if (!StudyStore(db).case_json(id_of(req))) {
    throw ApiError(404, "Not found", "no run " + req.matches[1].str());
  }
}

RunFilter run_filter_of(const httplib::Request& req) {
  RunFilter f;
  f.study_id = id_param(req, "study_id");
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

void add_run_routes(RouteTable& routes, const RouteContext& context) {
  routes.push_back(
      {"GET",
       "/api/runs",
       "Runs across studies; filters: study_id, state, outcome, branch, and case values as "
       "param.<case path>[.eq|.ne|.lt|.le|.gt|.ge]=value",
       {"page_size", "page_token", "study_id", "state", "outcome", "branch", "param.*"},
       [context](const httplib::Request& req, httplib::Response& res) {
         auto d = context.db();
         send_json(res, page_json(StudyStore(*d).runs(run_filter_of(req), page_of(req))));
       }});
  routes.push_back({"GET",
                    "/api/runs/{id}",
                    "One run: state, progress, case, attempts, and the stored steps that used "
                    "all of the case's time.inner_max_cycles",
                    {},
                    [context](const httplib::Request& req, httplib::Response& res) {
                      auto d = context.db();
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
       [context](const httplib::Request& req, httplib::Response& res) {
         auto d = context.db();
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
  routes.push_back(
      run_rows_route("/api/runs/{id}/checkpoints",
                     "The run's registered checkpoints, newest first",
                     "checkpoints",
                     context,
                     [](ResultStore& r, std::int64_t id) { return r.checkpoints(id); }));
  routes.push_back({"POST",
                    "/api/runs/{id}/cancel",
                    "Cancel a queued or running run",
                    {},
                    [context](const httplib::Request& req, httplib::Response& res) {
                      auto d = context.db();
                      require_run(*d, req);
                      if (JobQueue(*d, context.queue()).cancel_run(id_of(req)) == 0) {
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
                    [context](const httplib::Request& req, httplib::Response& res) {
                      auto d = context.db();
                      require_run(*d, req);
                      if (JobQueue(*d, context.queue()).requeue_dead(id_of(req)) == 0) {
                        throw ApiError(409,
                                       "Not dead",
                                       "only a dead run can be re-queued; run " +
                                           req.matches[1].str() + " is not");
                      }
                      send_json(res, *StudyStore(*d).run(id_of(req)));
                    },
                    true});
  add_snapshot_routes(routes, context);
}

}  // namespace rollsim::server
