// SPDX-License-Identifier: MIT
// Studies: submitted (validated and expanded into queued runs), listed, read with their runs,
// cancelled and resumed.
#include <optional>
#include <string>

#include "http/openapi_schemas.hpp"
#include "http/pagination.hpp"
#include "http/problem_details.hpp"
#include "http/request_params.hpp"
#include "http/routes/routes.hpp"
#include "http/routes/runs.hpp"
#include "store/database_store.hpp"
#include "store/job_queue.hpp"
#include "store/steady_solutions.hpp"
#include "store/study_expander.hpp"
#include "store/study_store.hpp"

namespace rollsim::server {
namespace {

using json = nlohmann::json;

// A study answered: where it lives.
json study_response(const std::string& description) {
  json response = oas::json_response(description, oas::ref("Study"));
  response["headers"] = {
      {"Location",
       {{"description", "/api/studies/{id} of the study"}, {"schema", {{"type", "string"}}}}}};
  return response;
}

// The 404 of a route about a study of the path that does not exist.
void require_study(Db& db, const httplib::Request& req) {
  if (!StudyStore(db).study(id_of(req))) {
    throw ApiError(404, "Not found", "no study " + req.matches[1].str());
  }
}

// POST `path`: `change` (JobQueue&, study id) applied to the study of the path, answered as
// {`key`: the number of runs it changed}.
template <class Change>
Route count_route(std::string path,
                  std::string summary,
                  const std::string& key,
                  const std::string& description,
                  const RouteContext& context,
                  Change change) {
  return {
      "POST",
      std::move(path),
      std::move(summary),
      {},
      {{"responses",
        {{"200",
          oas::json_response(description, oas::object({{key, oas::integer(0)}}, {key}, true))}}}},
      [context, key, change](const httplib::Request& req, httplib::Response& res) {
        auto d = context.db();
        require_study(*d, req);
        JobQueue queue(*d, context.queue());
        send_json(res, {{key, change(queue, id_of(req))}});
      },
      true};
}

}  // namespace

void add_study_routes(RouteTable& routes, const RouteContext& context) {
  routes.push_back(
      {"POST",
       "/api/studies",
       "Submit a study: validated and expanded into queued runs (202); Idempotency-Key makes a "
       "retry return the same study",
       {},
       {{"requestBody", oas::json_body(oas::ref("StudyDocument"))},
        {"parameters",
         {oas::header("Idempotency-Key",
                      oas::text(1, 200),
                      "A retry with the same key returns the study of the first (200); the key "
                      "with another study is a 409",
                      false)}},
        {"responses",
         {{"202", study_response("Validated, expanded and queued")},
          {"200", study_response("The study submitted earlier with this Idempotency-Key")},
          {"409", oas::problem("The Idempotency-Key names an earlier, different study")},
          {"422", oas::problem("Not a valid study (not JSON included), naming the value")}}}},
       [context](const httplib::Request& req, httplib::Response& res) {
         Study study;
         try {
           study = expand_study_text(
               req.body,
               [&context](int id) {
                 auto d = context.db();
                 return DatabaseStore(*d).table(id);
               },
               [&context](int id) {
                 auto d = context.db();
                 return steady_solution_to_start_from(*d, context.options.data, id);
               });
         } catch (const StudyError& e) {
           throw ApiError(422, "Invalid study", e.what(), e.problems());
         }
         // A path would be opened on the server's machine (any file it can read); the command
         // line, on the user's own, keeps them. A stored run's is the server's own resolution.
         for (const ExpandedRun& run : study.runs) {
           const json& steady = run.case_json.at("steady");
           if (!steady.at("restart").get<std::string>().empty() &&
               steady.at("restart_from").is_null()) {
             throw ApiError(422,
                            "Invalid study",
                            "case.steady.restart: a study submitted to the service names no file "
                            "of the server; leave it empty, or start from a stored run's steady "
                            "solution with case.steady.restart_from {\"run\": id}",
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
         auto d = context.db();
         StudyStore store(*d);
         const Submission s = store.submit(study, key, context.options.max_attempts);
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
  routes.push_back(
      {"GET",
       "/api/studies",
       "Studies, oldest first, with run counts by state",
       page_parameters(),
       {{"responses",
         {{"200", oas::json_response("A page of studies", oas::page(oas::ref("StudySummary")))}}}},
       [context](const httplib::Request& req, httplib::Response& res) {
         auto d = context.db();
         send_json(res, page_json(StudyStore(*d).studies(page_of(req))));
       }});
  routes.push_back({"GET",
                    "/api/studies/{id}",
                    "One study: its document, counts and progress",
                    {},
                    {{"responses", {{"200", oas::json_response("The study", oas::ref("Study"))}}}},
                    [context](const httplib::Request& req, httplib::Response& res) {
                      auto d = context.db();
                      const auto s = StudyStore(*d).study(id_of(req));
                      if (!s) throw ApiError(404, "Not found", "no study " + req.matches[1].str());
                      send_json(res, *s);
                    }});
  routes.push_back(
      {"GET",
       "/api/studies/{id}/runs",
       "The runs of a study (filters as /api/runs)",
       run_query_parameters(false),
       {{"responses",
         {{"200", oas::json_response("A page of its runs", oas::page(oas::ref("RunSummary")))}}}},
       [context](const httplib::Request& req, httplib::Response& res) {
         auto d = context.db();
         StudyStore store(*d);
         require_study(*d, req);
         RunFilter f = run_filter_of(req);
         f.study_id = id_of(req);
         send_json(res, page_json(store.runs(f, page_of(req))));
       }});
  routes.push_back(count_route("/api/studies/{id}/cancel",
                               "Cancel the study's unfinished runs",
                               "cancelled_runs",
                               "How many runs it cancelled",
                               context,
                               [](JobQueue& q, std::int64_t id) { return q.cancel_study(id); }));
  routes.push_back(count_route("/api/studies/{id}/resume",
                               "Re-queue the study's cancelled runs (finished runs are left alone)",
                               "requeued_runs",
                               "How many runs it queued again",
                               context,
                               [](JobQueue& q, std::int64_t id) { return q.resume_study(id); }));
}

}  // namespace rollsim::server
