// SPDX-License-Identifier: MIT
// A worker on another machine (rollsim-worker --server URL): the RunBackend over the study
// service's REST API, checkpoint files included (uploaded after each is written, downloaded for
// a resume). Calls that fail for want of an answer or with a 5xx are retried with backoff; the
// server makes every retried write safe (a report applied twice stores its rows once).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "run_backend.hpp"

namespace rollsim::worker {

struct RemoteSettings {
  std::string url;                      // http://host:port (or https://) of rollsim-server
  std::string token;                    // its bearer token ("" : none)
  double timeout_s = 30.0;              // to connect, and for each read or write of a request
  double retry_for_s = 60.0;            // a failing call is retried this long (about a lease)
  double heartbeat_retry_for_s = 20.0;  // a heartbeat this long (until the next one is due)

  // Throws std::invalid_argument naming the field.
  void validate() const;
};

class RemoteBackend : public RunBackend {
 public:
  explicit RemoteBackend(RemoteSettings settings);
  ~RemoteBackend() override;
  RemoteBackend(const RemoteBackend&) = delete;
  RemoteBackend& operator=(const RemoteBackend&) = delete;

  // The server's lease and attempts. A worker asks first: a wrong URL or token shows at once.
  server::QueueSettings queue_settings();

  // Not retried: a claim applied whose answer is lost would claim a second run, the first one
  // held until its lease expires. The worker's next poll claims again.
  std::optional<server::Claim> claim(const std::string& worker) override;
  bool heartbeat(const server::Lease& lease) override;
  bool release(const server::Lease& lease) override;
  bool fail_attempt(const server::Lease& lease, const std::string& error) override;
  bool fail_run(const server::Lease& lease, const std::string& error) override;
  std::vector<server::CheckpointRow> checkpoints(const server::Lease& lease) override;
  bool discard_after(const server::Lease& lease, int step) override;
  bool report(const server::Lease& lease, const server::ProgressReport& report) override;
  bool complete(const server::Lease& lease,
                const std::vector<server::OutcomeRow>& outcomes) override;
  // Returns the server's path of the file.
  std::optional<std::string> upload_checkpoint(const server::Lease& lease,
                                               const std::string& local_path,
                                               int step,
                                               const std::string& sha256) override;
  // Downloads into `run_dir`/checkpoints under CheckpointStore's name, so that the local store
  // counts it among its generations, unless the file there already has the registered SHA-256.
  std::string fetch_checkpoint(const server::Lease& lease,
                               const server::CheckpointRow& row,
                               const std::string& run_dir) override;
  // Uploaded to the server, which reads and registers it.
  bool store_steady_solution(const server::Lease& lease,
                             const std::string& local_path,
                             const std::string& sha256) override;
  // Downloads into `run_dir`/restart.h5, unless the file there already has the recorded SHA-256.
  std::string fetch_steady_solution(const server::Lease& lease,
                                    const SteadySettings& steady,
                                    const std::string& run_dir) override;
  // Uploaded to the server, which reads and registers it.
  std::optional<std::int64_t> complete_database(const server::Lease& lease,
                                                const std::string& local_path,
                                                const std::string& sha256) override;

 private:
  struct Impl;  // holds the httplib client: its header stays out of this one
  std::unique_ptr<Impl> impl_;
};

}  // namespace rollsim::worker
