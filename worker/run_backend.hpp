// SPDX-License-Identifier: MIT
// What a worker needs from the study service, whether it reaches the database directly (same
// machine, --db) or the REST API (--server): claims, fenced reports and the registered
// checkpoints, with their files where the worker and whoever resumes the run can read them.
// Every call but claim carries the lease; the writes return false (nullopt) once it is lost.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "case/case.hpp"
#include "store/job_queue.hpp"
#include "store/result_store.hpp"

namespace rollsim::worker {

class RunBackend {
 public:
  virtual ~RunBackend() = default;
  virtual std::optional<server::Claim> claim(const std::string& worker) = 0;
  virtual bool heartbeat(const server::Lease& lease) = 0;
  virtual bool release(const server::Lease& lease) = 0;
  virtual bool fail_attempt(const server::Lease& lease, const std::string& error) = 0;
  virtual bool fail_run(const server::Lease& lease, const std::string& error) = 0;
  // Newest first.
  virtual std::vector<server::CheckpointRow> checkpoints(const server::Lease& lease) = 0;
  virtual bool discard_after(const server::Lease& lease, int step) = 0;
  virtual bool report(const server::Lease& lease, const server::ProgressReport& report) = 0;
  virtual bool complete(const server::Lease& lease,
                        const std::vector<server::OutcomeRow>& outcomes) = 0;
  // The checkpoint file `local_path` (just written, with this SHA-256) made readable to whoever
  // resumes the run; returns the path its report registers, nullopt once the lease is lost.
  virtual std::optional<std::string> upload_checkpoint(const server::Lease& lease,
                                                       const std::string& local_path,
                                                       int step,
                                                       const std::string& sha256) = 0;
  // The file of a registered checkpoint where this worker can read it, fetched into
  // `run_dir`/checkpoints first if it is elsewhere; throws if it cannot be had. The caller
  // verifies what it reads.
  virtual std::string fetch_checkpoint(const server::Lease& lease,
                                       const server::CheckpointRow& row,
                                       const std::string& run_dir) = 0;
  // A run's steady start as a solution file `local_path` (just written, with this SHA-256), made
  // the service's and registered as the run's steady solution, which later studies may start
  // from (steady.restart_from); false once the lease is lost.
  virtual bool store_steady_solution(const server::Lease& lease,
                                     const std::string& local_path,
                                     const std::string& sha256) = 0;
  // steady.restart where this worker can read it: a stored run's steady solution
  // (steady.restart_from) fetched into `run_dir` if it is elsewhere. Throws run::InputError if
  // the service has no such file; the caller verifies what it reads.
  virtual std::string fetch_steady_solution(const server::Lease& lease,
                                            const SteadySettings& steady,
                                            const std::string& run_dir) = 0;
  // A database run's end: the database file `local_path` (just written, with this SHA-256)
  // made the service's and registered; returns the database's id, nullopt once the lease is
  // lost.
  virtual std::optional<std::int64_t> complete_database(const server::Lease& lease,
                                                        const std::string& local_path,
                                                        const std::string& sha256) = 0;
};

// The study database on this machine, through its own connection.
class LocalBackend : public RunBackend {
 public:
  LocalBackend(const std::string& db_path, server::QueueSettings settings);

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
  // The same disk as the server's: the file stays where it is.
  std::optional<std::string> upload_checkpoint(const server::Lease& lease,
                                               const std::string& local_path,
                                               int step,
                                               const std::string& sha256) override;
  std::string fetch_checkpoint(const server::Lease& lease,
                               const server::CheckpointRow& row,
                               const std::string& run_dir) override;
  bool store_steady_solution(const server::Lease& lease,
                             const std::string& local_path,
                             const std::string& sha256) override;
  // The file named by steady.restart, in the server's data directory on this disk.
  std::string fetch_steady_solution(const server::Lease& lease,
                                    const SteadySettings& steady,
                                    const std::string& run_dir) override;
  // The file stays where it is, as the database's.
  std::optional<std::int64_t> complete_database(const server::Lease& lease,
                                                const std::string& local_path,
                                                const std::string& sha256) override;

 private:
  server::Db db_;
  server::JobQueue queue_;
  server::ResultStore results_;
};

}  // namespace rollsim::worker
