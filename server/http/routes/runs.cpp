// SPDX-License-Identifier: MIT
// Runs across studies and one run: its state, history, checkpoints and surface C_p snapshots,
// cancel and requeue.
#include "http/routes/runs.hpp"

#include <filesystem>
#include <set>
#include <vector>

#include "case/case_json.hpp"
#include "http/openapi_schemas.hpp"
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

constexpr std::int64_t kMaxAfterStep = 1 << 30;

// A query value as JSON when it parses as a number, else the text itself ("jst").
json value_of(const std::string& text) {
  json v = json::parse(text, nullptr, false);
  return v.is_number() || v.is_boolean() ? v : json(text);
}

// A run's outcome: its end's classification, or a database run's "database".
std::vector<std::string> run_outcomes() {
  std::vector<std::string> values = oas::kClassifications;
  values.push_back("database");
  return values;
}

// The stored case's inner cycle limit, read as a value rather than by parsing the case: a case
// stored under earlier, looser ranges must still be shown, not answered with a 500.
int stored_inner_max_cycles(const json& stored_case) {
  const json::json_pointer key("/time/inner_max_cycles");
  return stored_case.contains(key) && stored_case[key].is_number_integer()
             ? stored_case[key].get<int>()
             : CaseSpec{}.time.inner_max_cycles;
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
       {{"responses",
         {{"200",
           oas::json_response(
               "The snapshots",
               run_rows_schema("snapshots",
                               oas::object({{"tau", oas::number()}, {"file", {{"type", "string"}}}},
                                           {"tau", "file"},
                                           true)))}}}},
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
       {{"tau", oas::number(), "The snapshot's tau (the latest unless given)"}},
       {{"responses",
         {{"200",
           oas::json_response("The planform's C_p at the snapshot",
                              oas::object({{"run_id", oas::integer(1)},
                                           {"snapshot", oas::nullable({{"type", "object"}})}},
                                          {"run_id", "snapshot"},
                                          true))},
          {"404", oas::problem("No such run, or no snapshot at this tau")}}}},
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
  f.state = enum_param(req, "state", oas::kRunStates);
  f.outcome = enum_param(req, "outcome", run_outcomes());
  f.branch = enum_param(req, "branch", oas::kBranches);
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

QueryParameter case_value_parameter() {
  return {"param",
          {{"type", "object"},
           {"propertyNames", {{"pattern", R"(^param\.[A-Za-z0-9_]+(\.[A-Za-z0-9_]+)*$)"}}},
           {"additionalProperties", {{"type", "string"}}},
           {"examples", {{{"param.numerics.dissipation.vis4.lt", "2"}}}}},
          "Case values, each as param.<case path>[.eq|.ne|.lt|.le|.gt|.ge]=value (eq unless "
          "given): a number, or text such as jst; lt, le, gt and ge need a finite number. A path "
          "that is no key of a case is a 400."};
}

std::vector<QueryParameter> run_query_parameters(bool study_id) {
  std::vector<QueryParameter> query = page_parameters();
  if (study_id) query.push_back({"study_id", oas::integer(1), "Of this study only"});
  query.push_back({"state", oas::ref("RunState"), ""});
  query.push_back({"outcome", oas::one_of(run_outcomes()), "The classification of its end"});
  query.push_back({"branch", oas::ref("Branch"), "The branch of its end"});
  query.push_back(case_value_parameter());
  return query;
}

nlohmann::json run_rows_schema(const std::string& key, const nlohmann::json& row) {
  return oas::object({{"run_id", oas::integer(1)}, {key, oas::array(row)}}, {"run_id", key}, true);
}

void add_run_routes(RouteTable& routes, const RouteContext& context) {
  routes.push_back(
      {"GET",
       "/api/runs",
       "Runs across studies; filters: study_id, state, outcome, branch, and case values as "
       "param.<case path>[.eq|.ne|.lt|.le|.gt|.ge]=value",
       run_query_parameters(true),
       {{"responses",
         {{"200", oas::json_response("A page of runs", oas::page(oas::ref("RunSummary")))}}}},
       [context](const httplib::Request& req, httplib::Response& res) {
         auto d = context.db();
         send_json(res, page_json(StudyStore(*d).runs(run_filter_of(req), page_of(req))));
       }});
  routes.push_back({"GET",
                    "/api/runs/{id}",
                    "One run: state, progress, case, attempts, and the stored steps that used "
                    "all of the case's time.inner_max_cycles",
                    {},
                    {{"responses", {{"200", oas::json_response("The run", oas::ref("Run"))}}}},
                    [context](const httplib::Request& req, httplib::Response& res) {
                      auto d = context.db();
                      auto r = StudyStore(*d).run(id_of(req));
                      if (!r) throw ApiError(404, "Not found", "no run " + req.matches[1].str());
                      (*r)["steps_at_inner_max_cycles"] =
                          flow::steps_at_inner_max_cycles(ResultStore(*d).history(id_of(req)),
                                                          stored_inner_max_cycles((*r)["case"]));
                      send_json(res, *r);
                    }});
  routes.push_back(
      {"GET",
       "/api/runs/{id}/history",
       "The roll history: JSON columns, or ?format=csv (history.csv's layout); after_step "
       "returns only later rows",
       {{"format", oas::one_of({"json", "csv"}), "json unless given"},
        {"after_step", oas::integer(-1, kMaxAfterStep), "Only the rows of later steps"}},
       {{"responses",
         {{"200",
           {{"description", "The rows, steps ascending"},
            {"content",
             {{"application/json", {{"schema", run_rows_schema("rows", oas::ref("HistoryRow"))}}},
              {"text/csv",
               {{"schema",
                 {{"type", "string"},
                  {"description", "history.csv: a header line, then a line a step"}}}}}}}}}}}},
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
         const std::int64_t after = int_param(req, "after_step", -1, kMaxAfterStep).value_or(-1);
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
                     oas::ref("Checkpoint"),
                     context,
                     [](ResultStore& r, std::int64_t id) { return r.checkpoints(id); }));
  routes.push_back({"POST",
                    "/api/runs/{id}/cancel",
                    "Cancel a queued or running run",
                    {},
                    {{"responses",
                      {{"200", oas::json_response("The run, cancelled", oas::ref("Run"))},
                       {"409", oas::problem("The run has already ended")}}}},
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
                    {{"responses",
                      {{"200", oas::json_response("The run, queued again", oas::ref("Run"))},
                       {"409", oas::problem("The run is not dead")}}}},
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
