// SPDX-License-Identifier: MIT
// RemoteBackend over cpp-httplib's client: one connection per request (a kept-alive one would
// hold a server thread), JSON bodies, problem details turned into exception messages.
#include "server_client.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <regex>
#include <stdexcept>
#include <thread>

#include "io/atomic_file.hpp"
#include "io/sha256.hpp"
#include "run/input_error.hpp"

// Last: it brings <resolv.h>, whose _res macro breaks Eigen's headers if they come after it.
#include <httplib.h>

namespace rollsim::worker {
namespace {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr double kFirstRetryDelayS = 0.25;
constexpr double kLongestRetryDelayS = 5.0;

// What a request got: a status, with the body of a JSON answer or of a problem.
struct Reply {
  int status = 0;
  std::string body;
};

// A failure that another try may not have: the connection, not the request.
bool transient(httplib::Error e) {
  return e == httplib::Error::Connection || e == httplib::Error::ConnectionTimeout ||
         e == httplib::Error::Read || e == httplib::Error::Write ||
         e == httplib::Error::SSLConnection;
}

// The title and detail of a problem-details body, else the body's beginning.
std::string detail_of(const std::string& body) {
  const json problem = json::parse(body, nullptr, false);
  if (problem.is_object() && problem.contains("detail") && problem["detail"].is_string()) {
    return problem.value("title", std::string("error")) + ": " +
           problem["detail"].get<std::string>();
  }
  return body.substr(0, 300);
}

// An answer that is not the one asked for, with its status.
struct HttpStatus : std::runtime_error {
  HttpStatus(int code, const std::string& what) : std::runtime_error(what), status(code) {}
  int status;
};

// True for a 2xx, false for 409 (the lease is lost); anything else throws.
bool accepted(const std::string& what, const Reply& r) {
  if (r.status >= 200 && r.status < 300) return true;
  if (r.status == 409) return false;
  throw std::runtime_error(
      what + ": HTTP " + std::to_string(r.status) +
      (r.status == 401 ? " (the server wants its token: --token or ROLLSIM_TOKEN)" : "") + ": " +
      detail_of(r.body));
}

json parse_answer(const std::string& what, const Reply& r) {
  json answer = json::parse(r.body, nullptr, false);
  if (!answer.is_object()) throw std::runtime_error(what + ": the answer is not a JSON object");
  return answer;
}

std::string run_path(const server::Lease& lease, const std::string& rest) {
  return "/api/runs/" + std::to_string(lease.run_id) + rest;
}

void set_timeouts(httplib::Client& client, double seconds) {
  const auto whole = static_cast<time_t>(seconds);
  const auto micro = static_cast<time_t>((seconds - static_cast<double>(whole)) * 1e6);
  client.set_connection_timeout(whole, micro);
  client.set_read_timeout(whole, micro);
  client.set_write_timeout(whole, micro);
}

}  // namespace

void RemoteSettings::validate() const {
  static const std::regex kUrl(R"(https?://([^/:?#\s]+|\[[0-9A-Fa-f:.]+\])(:[0-9]{1,5})?)");
  if (!std::regex_match(url, kUrl)) {
    throw std::invalid_argument("url: '" + url +
                                "' is not http://host:port (or https://), without a path");
  }
  if (!(timeout_s > 0.0)) throw std::invalid_argument("timeout_s: must be positive");
  if (!(retry_for_s >= 0.0)) throw std::invalid_argument("retry_for_s: must be >= 0");
  if (!(heartbeat_retry_for_s >= 0.0)) {
    throw std::invalid_argument("heartbeat_retry_for_s: must be >= 0");
  }
}

struct RemoteBackend::Impl {
  explicit Impl(RemoteSettings s) : settings(std::move(s)), client(settings.url) {
    if (!client.is_valid()) throw std::invalid_argument("url: '" + settings.url + "' unusable");
    set_timeouts(client, settings.timeout_s);
    if (!settings.token.empty()) client.set_bearer_token_auth(settings.token.c_str());
  }

  // Sends `request` until it gets an answer below 500, retrying a transient failure with a
  // doubling delay while `retry_for_s` lasts; then throws with the last failure. A 429 is
  // transient too: the server's bound on one address's connections, which workers behind one
  // address (a NAT) share.
  Reply call(const std::string& what,
             double retry_for_s,
             const std::function<httplib::Result()>& request) {
    const Clock::time_point start = Clock::now();
    double delay = kFirstRetryDelayS;
    for (;;) {
      const httplib::Result result = request();
      std::string failure;
      if (result) {
        if (result->status < 500 && result->status != 429) return {result->status, result->body};
        failure = "HTTP " + std::to_string(result->status) + ": " + detail_of(result->body);
      } else {
        failure = httplib::to_string(result.error());
        if (!transient(result.error())) throw std::runtime_error(what + ": " + failure);
      }
      const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
      if (elapsed + delay > retry_for_s) {
        char tried[64];
        std::snprintf(tried, sizeof tried, " (given up after %.1f s of retries)", elapsed);
        throw std::runtime_error(what + ": " + failure + tried);
      }
      std::fprintf(
          stderr, "worker: %s: %s; again in %.2f s\n", what.c_str(), failure.c_str(), delay);
      std::this_thread::sleep_for(std::chrono::duration<double>(delay));
      delay = std::min(2.0 * delay, kLongestRetryDelayS);
    }
  }

  Reply post(const std::string& what,
             const std::string& path,
             const json& body,
             double retry_for_s) {
    const std::string text = body.dump();
    return call(what, retry_for_s, [&] { return client.Post(path, text, "application/json"); });
  }

  // A lease route: the token goes in the body.
  bool lease_call(const server::Lease& lease,
                  const std::string& action,
                  json body,
                  double retry_for_s) {
    body["lease_token"] = lease.token;
    const std::string what = action + " of run " + std::to_string(lease.run_id);
    return accepted(what, post(what, run_path(lease, "/lease/" + action), body, retry_for_s));
  }

  // PUTs the file at `local_path` (with its SHA-256) to `path` under the lease: the answer when
  // accepted, nullopt once the lease is lost.
  std::optional<json> put_file(const server::Lease& lease,
                               const std::string& path,
                               const std::string& local_path,
                               const std::string& sha256) {
    const std::string what = "upload of " + local_path;
    const httplib::Headers headers = {{"X-Lease-Token", lease.token}, {"X-Content-SHA256", sha256}};
    const std::size_t size = std::filesystem::file_size(local_path);
    const Reply r = call(what, settings.retry_for_s, [&] {
      auto file = std::make_shared<std::ifstream>(local_path, std::ios::binary);
      return client.Put(
          path,
          headers,
          size,
          [file](std::size_t offset, std::size_t length, httplib::DataSink& sink) {
            std::vector<char> buffer(std::min<std::size_t>(length, 1 << 16));
            file->seekg(static_cast<std::streamoff>(offset));
            file->read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
            return static_cast<bool>(*file) && sink.write(buffer.data(), buffer.size());
          },
          "application/x-hdf5");
    });
    if (!accepted(what, r)) return std::nullopt;
    return parse_answer(what, r);
  }

  // GETs `path` into `local` (written atomically once `check(temporary)` has not thrown);
  // an answer other than 200 throws HttpStatus.
  void download(const std::string& what,
                const std::string& path,
                const std::string& local,
                const std::function<void(const std::string&)>& check) {
    io::write_atomically(local, [&](const std::string& temporary) {
      std::ofstream out;
      int status = 0;
      std::string problem;  // the body of an answer that is not the file
      const Reply r = call(what, settings.retry_for_s, [&] {
        out.close();
        out.clear();
        out.open(temporary, std::ios::binary | std::ios::trunc);
        problem.clear();
        return client.Get(
            path,
            [&](const httplib::Response& response) {
              status = response.status;
              return true;
            },
            [&](const char* data, std::size_t size) {
              if (status != 200) {
                problem.append(data, std::min<std::size_t>(size, 4096));
                return true;
              }
              out.write(data, static_cast<std::streamsize>(size));
              return static_cast<bool>(out);
            });
      });
      out.close();
      if (r.status != 200) {
        throw HttpStatus(r.status,
                         what + ": HTTP " + std::to_string(r.status) + ": " + detail_of(problem));
      }
      if (!out) throw std::runtime_error(temporary + ": cannot write the download");
      check(temporary);
    });
  }

  RemoteSettings settings;
  httplib::Client client;
};

RemoteBackend::RemoteBackend(RemoteSettings settings) {
  settings.validate();
  impl_ = std::make_unique<Impl>(std::move(settings));
}

RemoteBackend::~RemoteBackend() = default;

server::QueueSettings RemoteBackend::queue_settings() {
  const std::string what = "the settings of " + impl_->settings.url;
  const Reply r = impl_->call(
      what, impl_->settings.retry_for_s, [&] { return impl_->client.Get("/api/worker/settings"); });
  if (!accepted(what, r)) throw std::runtime_error(what + ": HTTP 409");
  const json answer = parse_answer(what, r);
  try {
    server::QueueSettings s{answer.at("lease_s").get<double>(),
                            answer.at("max_attempts").get<int>()};
    s.validate();
    return s;
  } catch (const std::exception& e) {
    throw std::runtime_error(what + ": " + e.what());
  }
}

std::optional<server::Claim> RemoteBackend::claim(const std::string& worker) {
  const std::string what = "claim";
  const Reply r = impl_->post(what, "/api/worker/claim", {{"worker", worker}}, 0.0);
  if (!accepted(what, r)) throw std::runtime_error(what + ": HTTP 409: " + detail_of(r.body));
  if (r.status == 204) return std::nullopt;
  const json answer = parse_answer(what, r);
  try {
    return server::Claim{
        {answer.at("run_id").get<std::int64_t>(), answer.at("lease_token").get<std::string>()},
        answer.at("case").dump(),
        answer.at("fingerprint").get<std::string>(),
        answer.at("engine").get<std::string>(),
        answer.at("attempts").get<int>()};
  } catch (const json::exception& e) {
    throw std::runtime_error(what + ": the answer is not a claim: " + e.what());
  }
}

bool RemoteBackend::heartbeat(const server::Lease& lease) {
  return impl_->lease_call(
      lease, "heartbeat", json::object(), impl_->settings.heartbeat_retry_for_s);
}

bool RemoteBackend::release(const server::Lease& lease) {
  return impl_->lease_call(lease, "release", json::object(), impl_->settings.retry_for_s);
}

bool RemoteBackend::fail_attempt(const server::Lease& lease, const std::string& error) {
  return impl_->lease_call(
      lease, "fail", {{"scope", "attempt"}, {"error", error}}, impl_->settings.retry_for_s);
}

bool RemoteBackend::fail_run(const server::Lease& lease, const std::string& error) {
  return impl_->lease_call(
      lease, "fail", {{"scope", "run"}, {"error", error}}, impl_->settings.retry_for_s);
}

std::vector<server::CheckpointRow> RemoteBackend::checkpoints(const server::Lease& lease) {
  const std::string what = "checkpoints of run " + std::to_string(lease.run_id);
  const std::string path = run_path(lease, "/checkpoints");
  const Reply r =
      impl_->call(what, impl_->settings.retry_for_s, [&] { return impl_->client.Get(path); });
  if (!accepted(what, r)) throw std::runtime_error(what + ": HTTP 409");
  const json answer = parse_answer(what, r);
  const json items = answer.value("checkpoints", json());
  if (!items.is_array()) throw std::runtime_error(what + ": the answer has no checkpoints");
  std::vector<server::CheckpointRow> rows(items.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    server::from_json(items[i], rows[i], "checkpoints[" + std::to_string(i) + "]");
  }
  return rows;
}

bool RemoteBackend::discard_after(const server::Lease& lease, int step) {
  return impl_->lease_call(lease, "discard-after", {{"step", step}}, impl_->settings.retry_for_s);
}

bool RemoteBackend::report(const server::Lease& lease, const server::ProgressReport& report) {
  return impl_->lease_call(lease, "report", to_json(report), impl_->settings.retry_for_s);
}

bool RemoteBackend::complete(const server::Lease& lease,
                             const std::vector<server::OutcomeRow>& outcomes) {
  json items = json::array();
  for (const server::OutcomeRow& o : outcomes) items.push_back(to_json(o));
  return impl_->lease_call(lease, "complete", {{"outcomes", items}}, impl_->settings.retry_for_s);
}

std::optional<std::string> RemoteBackend::upload_checkpoint(const server::Lease& lease,
                                                            const std::string& local_path,
                                                            int step,
                                                            const std::string& sha256) {
  const std::optional<json> answer = impl_->put_file(
      lease, run_path(lease, "/lease/checkpoint?step=" + std::to_string(step)), local_path, sha256);
  if (!answer) return std::nullopt;
  if (!answer->contains("path") || !(*answer)["path"].is_string()) {
    throw std::runtime_error("upload of " + local_path + ": the answer names no path");
  }
  return (*answer)["path"].get<std::string>();
}

std::optional<std::int64_t> RemoteBackend::complete_database(const server::Lease& lease,
                                                             const std::string& local_path,
                                                             const std::string& sha256) {
  const std::optional<json> answer =
      impl_->put_file(lease, run_path(lease, "/lease/database"), local_path, sha256);
  if (!answer) return std::nullopt;
  if (!answer->contains("database") || !(*answer)["database"].is_number_integer()) {
    throw std::runtime_error("upload of " + local_path + ": the answer names no database");
  }
  return (*answer)["database"].get<std::int64_t>();
}

std::string RemoteBackend::fetch_checkpoint(const server::Lease& lease,
                                            const server::CheckpointRow& row,
                                            const std::string& run_dir) {
  const std::filesystem::path dir = std::filesystem::path(run_dir) / "checkpoints";
  const std::string local = (dir / server::checkpoint_file_name(row.step)).string();
  if (std::filesystem::exists(local) && io::sha256_file_hex(local) == row.sha256) return local;
  std::filesystem::create_directories(dir);
  const std::string what = "download of the checkpoint of step " + std::to_string(row.step);
  impl_->download(
      what,
      run_path(lease, "/checkpoints/" + std::to_string(row.step) + "/file"),
      local,
      [&](const std::string& temporary) {
        if (io::sha256_file_hex(temporary) != row.sha256) {
          throw std::runtime_error(what + ": the file does not have the registered SHA-256");
        }
      });
  return local;
}

bool RemoteBackend::store_steady_solution(const server::Lease& lease,
                                          const std::string& local_path,
                                          const std::string& sha256) {
  return impl_->put_file(lease, run_path(lease, "/lease/steady"), local_path, sha256).has_value();
}

std::string RemoteBackend::fetch_steady_solution(const server::Lease&,
                                                 const SteadySettings& steady,
                                                 const std::string& run_dir) {
  if (!steady.restart_from) return steady.restart;
  const StoredRestart& from = *steady.restart_from;
  const std::string local = (std::filesystem::path(run_dir) / "restart.h5").string();
  if (std::filesystem::exists(local) && io::sha256_file_hex(local) == from.sha256) return local;
  const std::string what = "download of run " + std::to_string(from.run) + "'s steady solution";
  try {
    impl_->download(what,
                    "/api/runs/" + std::to_string(from.run) + "/steady/file",
                    local,
                    [](const std::string&) {});  // run::read_steady_restart checks its SHA-256
  } catch (const HttpStatus& e) {
    if (e.status != 404) throw;
    throw run::InputError(std::string("steady.restart_from: ") + e.what());
  }
  return local;
}

}  // namespace rollsim::worker
