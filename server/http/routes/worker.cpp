// SPDX-License-Identifier: MIT
// The routes of a worker on another machine (rollsim-worker --server): the same JobQueue and
// ResultStore calls as a local worker's, so the fencing is the same code. Lease routes carry
// the lease token in the body (the file uploads, whose body is the file, in X-Lease-Token) and
// answer 409 once the lease is gone. The checkpoint files travel through the server: a remote
// worker uploads each before the report that registers it, with the server's path, and
// downloads the one it resumes from; so do a run's steady solution and a database file.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "http/json_body.hpp"
#include "http/openapi_schemas.hpp"
#include "http/problem_details.hpp"
#include "http/request_params.hpp"
#include "http/routes/routes.hpp"
#include "http/routes/runs.hpp"
#include "http/server_files.hpp"
#include "io/aero_database_hdf5.hpp"
#include "io/checkpoint.hpp"
#include "io/sha256.hpp"
#include "io/solution_hdf5.hpp"
#include "store/result_store.hpp"
#include "store/steady_solutions.hpp"

namespace rollsim::server {
namespace {

using json = nlohmann::json;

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

// What a lease route answers, `done` its 204.
json lease_responses(const std::string& done) {
  return {{"204", oas::empty_response(done)},
          {"409", oas::problem("The lease is lost: expired, cancelled or another worker's")},
          {"422", oas::problem("A body member missing or of the wrong type, named")}};
}

// A lease route's operation: its body the lease token and `more` (the `required` of them too),
// `done` its 204.
json lease_operation(json more, std::vector<std::string> required, const std::string& done) {
  more["lease_token"] = oas::text(1, 200);
  required.push_back("lease_token");
  return {{"requestBody", oas::json_body(oas::object(more, required, true))},
          {"responses", lease_responses(done)}};
}

// An upload's operation: the file as the body, the lease and the checksum in headers; `created`
// the schema of its 201, `refused` what its 422 means.
json upload_operation(const std::string& what, const json& created, const std::string& refused) {
  json responses = lease_responses("");
  responses.erase("204");
  responses["201"] = oas::json_response("Stored", created);
  responses["422"] = oas::problem(refused);
  return {{"requestBody",
           {{"required", true},
            {"content",
             {{"application/octet-stream",
               {{"schema", {{"type", "string"}, {"contentMediaType", "application/x-hdf5"}}}}}}},
            {"description", what}}},
          {"parameters",
           {oas::header("X-Lease-Token", oas::text(1, 200), "The lease of the claim", true),
            oas::header("X-Content-SHA256",
                        {{"type", "string"}, {"pattern", "^[0-9a-f]{64}$"}},
                        "The SHA-256 of the body, lower-case hex; a body that differs is a 422",
                        true)}},
          {"responses", responses}};
}

// A 200 whose body is an HDF5 file.
json hdf5_response() {
  return {{"description", "The file"},
          {"content",
           {{"application/x-hdf5",
             {{"schema", {{"type", "string"}, {"contentMediaType", "application/x-hdf5"}}}}}}}};
}

// The file at `path` as the answer, read as it is sent.
void send_hdf5_file(httplib::Response& res, const std::string& path) {
  auto file = std::make_shared<std::ifstream>(path, std::ios::binary);
  res.set_content_provider(std::filesystem::file_size(path),
                           "application/x-hdf5",
                           [file](std::size_t offset, std::size_t length, httplib::DataSink& sink) {
                             std::vector<char> buffer(std::min<std::size_t>(length, 1 << 16));
                             file->seekg(static_cast<std::streamoff>(offset));
                             file->read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
                             return static_cast<bool>(*file) &&
                                    sink.write(buffer.data(), buffer.size());
                           });
}

// An upload's lease and SHA-256 (X-Lease-Token, X-Content-SHA256), the lease still held: checked
// before the body is taken, so that a stale worker's file is not written (its body is read and
// dropped); the fencing that counts is the registration's.
struct HeldUpload {
  Lease lease;
  std::string sha256;
};
HeldUpload held_upload(Db& db, const httplib::Request& req) {
  HeldUpload upload{upload_lease(req), upload_sha256(req)};
  require_run(db, req);
  if (!lease_holds(db, upload.lease)) throw lease_lost(upload.lease);
  return upload;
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

// Where the server keeps a run's files: absolute, as the local workers register theirs, for
// whoever reads the registration.
struct RunFiles {
  std::string data;

  std::filesystem::path dir(std::int64_t run_id) const {
    return std::filesystem::absolute(data) / "runs" / std::to_string(run_id);
  }
  std::string checkpoint(std::int64_t run_id, int step) const {
    return (dir(run_id) / "checkpoints" / checkpoint_file_name(step)).string();
  }
};

// The claim and the lease's life: heartbeat, release, fail, discard-after, complete.
void add_lease_routes(RouteTable& routes, const RouteContext& context) {
  routes.push_back(
      {"GET",
       "/api/worker/settings",
       "What a remote worker needs to know of this server: its lease [s] and the "
       "body limits [bytes]; also checks the worker's token",
       {},
       {{"responses",
         {{"200",
           oas::json_response(
               "The settings",
               oas::object({{"lease_s", oas::number()},
                            {"max_attempts", oas::integer(1)},
                            {"body_limit", oas::integer(1)},
                            {"checkpoint_limit", oas::integer(1)}},
                           {"lease_s", "max_attempts", "body_limit", "checkpoint_limit"},
                           true))}}}},
       [context](const httplib::Request&, httplib::Response& res) {
         const ServerOptions& o = context.options;
         send_json(res,
                   {{"lease_s", o.lease_s},
                    {"max_attempts", o.max_attempts},
                    {"body_limit", o.body_limit},
                    {"checkpoint_limit", o.checkpoint_limit}});
       },
       true});
  routes.push_back(
      {"POST",
       "/api/worker/claim",
       "Claim the oldest queued run under a new lease: {\"worker\": name} -> the claim (200), "
       "or 204 when the queue is empty",
       {},
       {{"requestBody",
         oas::json_body(oas::object({{"worker", oas::text(1, 200)}}, {"worker"}, true))},
        {"responses",
         {{"200",
           oas::json_response(
               "The claim: the run and its lease",
               oas::object({{"run_id", oas::integer(1)},
                            {"lease_token", {{"type", "string"}}},
                            {"case", oas::ref("Case")},
                            {"fingerprint", {{"type", "string"}}},
                            {"engine", {{"type", "string"}}},
                            {"attempts", oas::integer(0)}},
                           {"run_id", "lease_token", "case", "fingerprint", "engine", "attempts"},
                           true))},
          {"204", oas::empty_response("The queue is empty")},
          {"422", oas::problem("No worker name")}}}},
       [context](const httplib::Request& req, httplib::Response& res) {
         const json body = body_object(req, {"worker"});
         const std::string worker = string_member(body, "worker", 200);
         auto d = context.db();
         const std::optional<Claim> c = JobQueue(*d, context.queue()).claim(worker);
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
                    lease_operation({}, {}, "Extended"),
                    [context](const httplib::Request& req, httplib::Response& res) {
                      const Lease lease = lease_of(req, body_object(req, {"lease_token"}));
                      auto d = context.db();
                      require_run(*d, req);
                      if (!JobQueue(*d, context.queue()).heartbeat(lease)) throw lease_lost(lease);
                      res.status = 204;
                    },
                    true});
  routes.push_back(
      {"POST",
       "/api/runs/{id}/lease/release",
       "Give the run back to the queue without spending an attempt (the worker stops): "
       "{\"lease_token\"} -> 204",
       {},
       lease_operation({}, {}, "Released, or released before"),
       [context](const httplib::Request& req, httplib::Response& res) {
         const Lease lease = lease_of(req, body_object(req, {"lease_token"}));
         auto d = context.db();
         require_run(*d, req);
         if (!JobQueue(*d, context.queue()).release(lease) &&
             !attempt_ended(*d, lease, "released")) {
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
       lease_operation({{"scope", oas::one_of({"attempt", "run"})}, {"error", oas::text(1, 4000)}},
                       {"scope", "error"},
                       "The attempt ended, or had ended so"),
       [context](const httplib::Request& req, httplib::Response& res) {
         const json body = body_object(req, {"lease_token", "scope", "error"});
         const Lease lease = lease_of(req, body);
         const std::string scope = string_member(body, "scope", 20);
         const std::string error = string_member(body, "error", 4000);
         if (scope != "attempt" && scope != "run") {
           throw ApiError(
               422, "Invalid body", "scope: must be attempt or run", {{"scope", "attempt or run"}});
         }
         auto d = context.db();
         require_run(*d, req);
         JobQueue q(*d, context.queue());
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
       lease_operation(
           {{"step", oas::integer(-1, std::numeric_limits<int>::max())}}, {"step"}, "Discarded"),
       [context](const httplib::Request& req, httplib::Response& res) {
         const json body = body_object(req, {"lease_token", "step"});
         const Lease lease = lease_of(req, body);
         const auto step = body.find("step");
         if (step == body.end() || !step->is_number_integer() || step->get<std::int64_t>() < -1 ||
             step->get<std::int64_t>() > std::numeric_limits<int>::max()) {
           throw ApiError(
               422, "Invalid body", "step: must be an integer >= -1", {{"step", "not a step"}});
         }
         auto d = context.db();
         require_run(*d, req);
         if (!ResultStore(*d).discard_after(lease, step->get<int>())) throw lease_lost(lease);
         res.status = 204;
       },
       true});
  routes.push_back(
      {"POST",
       "/api/runs/{id}/lease/complete",
       "The run's end: {\"lease_token\", \"outcomes\": [as in /outcomes]} -> 204; the run "
       "succeeded",
       {},
       lease_operation({{"outcomes", oas::array(oas::ref("OutcomeRow"))}},
                       {"outcomes"},
                       "The run succeeded, or had"),
       [context](const httplib::Request& req, httplib::Response& res) {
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
         auto d = context.db();
         require_run(*d, req);
         if (!ResultStore(*d).complete(lease, outcomes) && !attempt_ended(*d, lease, "succeeded")) {
           throw lease_lost(lease);
         }
         res.status = 204;
       },
       true});
}

// What a run's worker reports (history, points, checkpoint registrations, progress) and the
// files that travel with it.
void add_report_routes(RouteTable& routes, const RouteContext& context) {
  const RunFiles files{context.options.data};
  const auto uploads = std::make_shared<Uploads>();
  routes.push_back(
      {"POST",
       "/api/runs/{id}/lease/report",
       "History rows (as in /history), a database run's points (as in /points), the "
       "registration of a checkpoint uploaded before, and progress: {\"lease_token\", \"rows\", "
       "\"points\", \"checkpoint\", \"checkpoint_steps_on_disk\", \"eta_s\"} -> 204; a retry "
       "of an applied report changes nothing and is 204 too",
       {},
       [] {
         json doc = lease_operation({{"rows", oas::array(oas::ref("HistoryRow"))},
                                     {"points", oas::array(oas::ref("DatabasePoint"))},
                                     {"checkpoint", oas::nullable(oas::ref("Checkpoint"))},
                                     {"checkpoint_steps_on_disk",
                                      oas::array(oas::integer(0, std::numeric_limits<int>::max()))},
                                     {"eta_s", oas::nullable(oas::number())}},
                                    {"rows", "checkpoint", "checkpoint_steps_on_disk", "eta_s"},
                                    "Applied, or applied before");
         doc["responses"]["422"] = oas::problem(
             "A member refused, a checkpoint not uploaded, or rows that differ from the stored "
             "ones");
         return doc;
       }(),
       [context, files](const httplib::Request& req, httplib::Response& res) {
         json body = body_object(
             req,
             {"lease_token", "rows", "points", "checkpoint", "checkpoint_steps_on_disk", "eta_s"});
         const Lease lease = lease_of(req, body);
         body.erase("lease_token");
         ProgressReport report;
         read_member(body, report, "");
         auto d = context.db();
         require_run(*d, req);
         // A stale worker learns that first, whatever else is wrong with its report.
         if (!lease_holds(*d, lease)) throw lease_lost(lease);
         if (report.checkpoint) {
           // Only a file that this server holds and has verified is registered: a path from
           // the worker's machine would mean nothing here.
           const CheckpointRow& c = *report.checkpoint;
           const std::string expected = files.checkpoint(lease.run_id, c.step);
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
           if (!results.report_retryable(lease, report, context.options.lease_s)) {
             throw lease_lost(lease);
           }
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
           for (const std::string& file : io::CheckpointStore(files.dir(lease.run_id)).list()) {
             if (!registered.count(std::filesystem::path(file).filename().string())) {
               std::filesystem::remove(file);
             }
           }
         }
         res.status = 204;
       },
       true});
  routes.push_back(
      {"PUT",
       "/api/runs/{id}/lease/checkpoint",
       "Upload the checkpoint file of ?step=N (body: its bytes; headers X-Lease-Token and "
       "X-Content-SHA256, hex) -> 201 {path}: the path its report registers",
       {{"step", oas::integer(0, std::numeric_limits<int>::max()), "The checkpoint's step"}},
       upload_operation("The checkpoint file",
                        oas::object({{"run_id", oas::integer(1)},
                                     {"step", oas::integer(0)},
                                     {"path", {{"type", "string"}}},
                                     {"sha256", {{"type", "string"}}},
                                     {"bytes", oas::integer(0)}},
                                    {"run_id", "step", "path", "sha256", "bytes"},
                                    true),
                        "The body's SHA-256 is not X-Content-SHA256"),
       nullptr,
       true,
       [context, files, uploads](const httplib::Request& req,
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
         auto d = context.db();
         const auto [lease, sha] = held_upload(*d, req);
         const std::string path = files.checkpoint(lease.run_id, static_cast<int>(*step));
         const std::int64_t bytes =
             receive_file(res, read, path, sha, *uploads, context.options.checkpoint_limit);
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
       upload_operation("The database file",
                        oas::object({{"run_id", oas::integer(1)},
                                     {"database", oas::integer(1)},
                                     {"path", {{"type", "string"}}}},
                                    {"run_id", "database", "path"},
                                    true),
                        "The body's SHA-256 is not X-Content-SHA256, or not a database"),
       nullptr,
       true,
       [context, files, uploads](const httplib::Request& req,
                                 httplib::Response& res,
                                 const httplib::ContentReader& read) {
         auto d = context.db();
         const auto [lease, sha] = held_upload(*d, req);
         const std::string path = (files.dir(lease.run_id) / "database.h5").string();
         receive_file(res, read, path, sha, *uploads, context.options.checkpoint_limit);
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
      {"PUT",
       "/api/runs/{id}/lease/steady",
       "Store the run's steady solution (body: its bytes; headers X-Lease-Token and "
       "X-Content-SHA256) -> 201 {path}: where the server keeps it",
       {},
       upload_operation("The steady solution file",
                        oas::object({{"run_id", oas::integer(1)},
                                     {"path", {{"type", "string"}}},
                                     {"sha256", {{"type", "string"}}}},
                                    {"run_id", "path", "sha256"},
                                    true),
                        "The body's SHA-256 is not X-Content-SHA256, or not a steady solution"),
       nullptr,
       true,
       [context, uploads](const httplib::Request& req,
                          httplib::Response& res,
                          const httplib::ContentReader& read) {
         auto d = context.db();
         const auto [lease, sha] = held_upload(*d, req);
         const std::string path = steady_solution_path(context.options.data, lease.run_id);
         receive_file(res, read, path, sha, *uploads, context.options.checkpoint_limit);
         try {
           io::read_solution_hdf5(path);
         } catch (const std::exception& e) {
           std::filesystem::remove(path);
           throw ApiError(
               422, "Invalid steady solution", std::string("the file is refused: ") + e.what());
         }
         if (!ResultStore(*d).store_steady_solution(lease, path, sha)) throw lease_lost(lease);
         send_json(res, {{"run_id", lease.run_id}, {"path", path}, {"sha256", sha}}, 201);
       }});
  routes.push_back(
      {"GET",
       "/api/runs/{id}/checkpoints/{step}/file",
       "Download a registered checkpoint file (application/x-hdf5), for a remote worker's resume",
       {},
       {{"responses",
         {{"200", hdf5_response()},
          {"404", oas::problem("No such run, or no checkpoint file of this step")}}}},
       [context](const httplib::Request& req, httplib::Response& res) {
         auto d = context.db();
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
         send_hdf5_file(res, row->path);
       },
       true});
  routes.push_back(
      {"GET",
       "/api/runs/{id}/steady/file",
       "Download a run's steady solution (application/x-hdf5): its steady start, which a study "
       "starts from with case.steady.restart_from {\"run\": id}",
       {},
       {{"responses",
         {{"200", hdf5_response()},
          {"404", oas::problem("No such run, or it has no steady solution")}}}},
       [context](const httplib::Request& req, httplib::Response& res) {
         auto d = context.db();
         require_run(*d, req);
         const std::string path = steady_solution_path(context.options.data, id_of(req));
         if (!ResultStore(*d).steady_solution(id_of(req)) || !std::filesystem::exists(path)) {
           throw ApiError(
               404, "Not found", "run " + std::to_string(id_of(req)) + " has no steady solution");
         }
         send_hdf5_file(res, path);
       },
       true});
}

}  // namespace

void add_worker_routes(RouteTable& routes, const RouteContext& context) {
  add_lease_routes(routes, context);
  add_report_routes(routes, context);
}

}  // namespace rollsim::server
