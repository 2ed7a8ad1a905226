// SPDX-License-Identifier: MIT
// Studies: submitted (validated and expanded into queued runs), listed, read with their runs,
// cancelled and resumed.
#include <optional>
#include <string>

#include "http/pagination.hpp"
#include "http/problem_details.hpp"
#include "http/request_params.hpp"
#include "http/routes/routes.hpp"
#include "http/routes/runs.hpp"
#include "store/database_store.hpp"
#include "store/job_queue.hpp"
#include "store/study_expander.hpp"
#include "store/study_store.hpp"

namespace rollsim::server {
namespace {

using json = nlohmann::json;

// The 404 of a route about a study of the path that does not exist.
void require_study(Db& db, const httplib::Request& req) {
  if (!StudyStore(db).study(id_of(req))) {
    throw ApiError(404, "Not found", "no study " + req.matches[1].str());
  }
}

}  // namespace

void add_study_routes(RouteTable& routes, const RouteContext& context) {
  routes.push_back(
      {"POST",
       "/api/studies",
       "Submit a study: validated and expanded into queued runs (202); Idempotency-Key makes a "
       "retry return the same study",
       {},
       [context](const httplib::Request& req, httplib::Response& res) {
         Study study;
         try {
           study = expand_study_text(req.body, [&context](int id) {
             auto d = context.db();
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
  routes.push_back({"GET",
                    "/api/studies",
                    "Studies, oldest first, with run counts by state",
                    {"page_size", "page_token"},
                    [context](const httplib::Request& req, httplib::Response& res) {
                      auto d = context.db();
                      send_json(res, page_json(StudyStore(*d).studies(page_of(req))));
                    }});
  routes.push_back({"GET",
                    "/api/studies/{id}",
                    "One study: its document, counts and progress",
                    {},
                    [context](const httplib::Request& req, httplib::Response& res) {
                      auto d = context.db();
                      const auto s = StudyStore(*d).study(id_of(req));
                      if (!s) throw ApiError(404, "Not found", "no study " + req.matches[1].str());
                      send_json(res, *s);
                    }});
  routes.push_back({"GET",
                    "/api/studies/{id}/runs",
                    "The runs of a study (filters as /api/runs)",
                    {"page_size", "page_token", "state", "outcome", "branch", "param.*"},
                    [context](const httplib::Request& req, httplib::Response& res) {
                      auto d = context.db();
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
                    [context](const httplib::Request& req, httplib::Response& res) {
                      auto d = context.db();
                      require_study(*d, req);
                      const int n = JobQueue(*d, context.queue()).cancel_study(id_of(req));
                      send_json(res, {{"cancelled_runs", n}});
                    },
                    true});
  routes.push_back({"POST",
                    "/api/studies/{id}/resume",
                    "Re-queue the study's cancelled runs (finished runs are left alone)",
                    {},
                    [context](const httplib::Request& req, httplib::Response& res) {
                      auto d = context.db();
                      require_study(*d, req);
                      const int n = JobQueue(*d, context.queue()).resume_study(id_of(req));
                      send_json(res, {{"requeued_runs", n}});
                    },
                    true});
}

}  // namespace rollsim::server
