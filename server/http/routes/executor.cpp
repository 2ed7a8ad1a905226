// SPDX-License-Identifier: MIT
// Where the workers run: the local workers of --workers N, or the Slurm executor's settings and
// its jobs (from the slurm_jobs table, which the executor keeps in step with squeue).
#include "http/openapi_schemas.hpp"
#include "http/problem_details.hpp"
#include "http/routes/routes.hpp"
#include "store/slurm_jobs.hpp"

namespace rollsim::server {
namespace {

// GET /api/executor's answer: the settings and jobs are there (and null-free) with kind slurm.
nlohmann::json executor_schema() {
  using namespace oas;
  const json text_value = {{"type", "string"}};
  const json settings = {{"partition", text_value},
                         {"account", text_value},
                         {"time", text_value},
                         {"cpus_per_task", integer(0)},
                         {"mem", text_value},
                         {"worker", text_value},
                         {"sbatch_args", array(text_value)},
                         {"max_jobs", integer(1)},
                         {"idle_s", number()},
                         {"script", text_value},
                         {"poll_s", number()},
                         {"cancel_grace_s", number()}};
  const json job = {{"job_id", integer(1)},
                    {"state", text_value},
                    {"live", {{"type", "boolean"}}},
                    {"submitted_at", number()},
                    {"ended_at", nullable(number())},
                    {"term_sent_at", nullable(number())},
                    {"killed_at", nullable(number())},
                    {"runs", array(integer(1))}};
  return object({{"kind", one_of({"local", "slurm"})},
                 {"workers", integer(0)},
                 {"settings", object(settings, {}, true)},
                 {"jobs",
                  array(object(job,
                               {"job_id",
                                "state",
                                "live",
                                "submitted_at",
                                "ended_at",
                                "term_sent_at",
                                "killed_at",
                                "runs"},
                               true))}},
                {"kind", "jobs"},
                true);
}

}  // namespace

void add_executor_routes(RouteTable& routes, const RouteContext& context) {
  routes.push_back(
      {"GET",
       "/api/executor",
       "Where the workers run: {kind: local, workers} or {kind: slurm, settings, jobs}; each job "
       "with its Slurm state, submit and end times, the signals sent and the runs it claimed",
       {},
       {{"responses",
         {{"200",
           oas::json_response("Where the workers run, and the Slurm jobs", executor_schema())}}}},
       [context](const httplib::Request&, httplib::Response& res) {
         const ServerOptions& o = context.options;
         if (o.executor != "slurm") {
           send_json(
               res,
               {{"kind", o.executor}, {"workers", o.workers}, {"jobs", nlohmann::json::array()}});
           return;
         }
         const SlurmOptions& s = o.slurm;
         const nlohmann::json settings = {{"partition", s.partition},
                                          {"account", s.account},
                                          {"time", s.time},
                                          {"cpus_per_task", s.cpus_per_task},
                                          {"mem", s.mem},
                                          {"worker", s.worker},
                                          {"sbatch_args", s.sbatch_args},
                                          {"max_jobs", s.max_jobs},
                                          {"idle_s", s.idle_s},
                                          {"script", s.script},
                                          {"poll_s", s.poll_s},
                                          {"cancel_grace_s", s.cancel_grace_s}};
         auto d = context.db();
         send_json(
             res,
             {{"kind", "slurm"}, {"settings", settings}, {"jobs", SlurmJobStore(*d).jobs_json()}});
       }});
}

}  // namespace rollsim::server
