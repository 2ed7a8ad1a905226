// SPDX-License-Identifier: MIT
// The equilibrium outcomes: across studies by filters, of one run, and a run's reclassification
// from its stored history.
#include <optional>
#include <string>
#include <vector>

#include "case/case_json.hpp"
#include "http/openapi_schemas.hpp"
#include "http/pagination.hpp"
#include "http/problem_details.hpp"
#include "http/request_params.hpp"
#include "http/routes/routes.hpp"
#include "http/routes/runs.hpp"
#include "store/outcome_rows.hpp"
#include "store/result_store.hpp"
#include "store/study_store.hpp"

namespace rollsim::server {
namespace {

std::vector<QueryParameter> outcome_query_parameters() {
  std::vector<QueryParameter> query = page_parameters();
  query.push_back({"kind", oas::one_of(oas::kOutcomeKinds), "A hold or a run's end"});
  query.push_back({"classification", oas::ref("Classification"), ""});
  query.push_back({"branch", oas::ref("Branch"), ""});
  query.push_back({"study_id", oas::integer(1), "Of this study only"});
  query.push_back({"state", oas::ref("RunState"), "Of runs in this state"});
  query.push_back(case_value_parameter());
  return query;
}

}  // namespace

void add_outcome_routes(RouteTable& routes, const RouteContext& context) {
  routes.push_back(
      {"GET",
       "/api/outcomes",
       "Equilibrium outcomes across studies; filters: kind, classification, branch, study_id, "
       "state, and case values as param.<case path>[.op]=value",
       outcome_query_parameters(),
       {{"responses",
         {{"200", oas::json_response("A page of outcomes", oas::page(oas::ref("Outcome")))}}}},
       [context](const httplib::Request& req, httplib::Response& res) {
         OutcomeFilter f;
         f.kind = enum_param(req, "kind", oas::kOutcomeKinds);
         f.classification = enum_param(req, "classification", oas::kClassifications);
         f.branch = enum_param(req, "branch", oas::kBranches);
         f.run.study_id = id_param(req, "study_id");
         f.run.state = enum_param(req, "state", oas::kRunStates);
         for (ParameterFilter& p : run_filter_of(req).parameters) {
           f.run.parameters.push_back(std::move(p));
         }
         auto d = context.db();
         send_json(res, page_json(StudyStore(*d).outcomes(f, page_of(req))));
       }});
  routes.push_back(run_rows_route("/api/runs/{id}/outcomes",
                                  "The run's equilibrium outcomes",
                                  "outcomes",
                                  oas::ref("OutcomeRow"),
                                  context,
                                  [](ResultStore& r, std::int64_t id) { return r.outcomes(id); }));
  routes.push_back(
      {"POST",
       "/api/runs/{id}/classify",
       "Recompute the run's equilibrium outcomes from its stored history",
       {},
       {{"responses",
         {{"200",
           oas::json_response("The new outcomes, stored",
                              run_rows_schema("outcomes", oas::ref("OutcomeRow")))},
          {"409",
           oas::problem("The run has no history yet, or its stored case is out of today's "
                        "ranges")}}}},
       [context](const httplib::Request& req, httplib::Response& res) {
         auto d = context.db();
         const std::optional<std::string> case_text = StudyStore(*d).case_json(id_of(req));
         if (!case_text) throw ApiError(404, "Not found", "no run " + req.matches[1].str());
         CaseSpec spec;
         try {
           spec = parse_case_text(*case_text);
         } catch (const std::invalid_argument& e) {
           // Stored under looser ranges than today's: the run stands, but cannot be reclassified.
           throw ApiError(409,
                          "Stored case out of range",
                          "run " + req.matches[1].str() + "'s stored case: " + e.what());
         }
         ResultStore results(*d);
         const std::vector<flow::StepRecord> history = results.history(id_of(req));
         if (history.empty()) {
           throw ApiError(409, "No history", "run " + req.matches[1].str() + " has no history yet");
         }
         const std::vector<OutcomeRow> rows = classify_history(spec, history, std::nullopt);
         results.replace_outcomes(id_of(req), rows);
         send_json(res, {{"run_id", id_of(req)}, {"outcomes", json_array(rows)}});
       },
       true});
}

}  // namespace rollsim::server
