// SPDX-License-Identifier: MIT
// A worker's life (service.md, "Runs and the queue"): claim a run, resume it from its newest
// verified checkpoint or start it, step it with heartbeats, report history rows with each
// checkpoint's registration, classify its equilibria at the end; on SIGTERM finish the step,
// checkpoint and release the lease; stop writing the moment the lease is lost.
#pragma once

#include <atomic>
#include <csignal>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "case/case.hpp"
#include "run_backend.hpp"

namespace rollsim::worker {

struct WorkerSettings {
  std::string data_dir;         // run directories: DATA/runs/<run id>/
  std::string name;             // shown in the run's attempts
  double heartbeat_s = 20.0;    // between lease extensions (the lease is 60 s)
  double poll_s = 1.0;          // between claims while the queue is empty
  double report_every_s = 1.0;  // history rows reach the store at least this often
  // Exit once no run was there to claim for this long [s] (a batch job should not hold its
  // allocation with the queue empty); unset: wait for runs until stopped.
  std::optional<double> exit_when_idle_s;

  // Throws std::invalid_argument naming the field.
  void validate() const;
};

// How a claimed run ended for this worker.
enum class RunEnd { kSucceeded, kReleased, kLeaseLost, kFailed, kRetry };

class JobRunner {
 public:
  // `connect` opens a new connection to the service (the heartbeat thread gets its own);
  // `stop_signal` is set by the signal handler.
  JobRunner(WorkerSettings settings,
            std::function<std::unique_ptr<RunBackend>()> connect,
            const volatile std::sig_atomic_t& stop_signal);

  // Claims and runs until stopped (or idle for exit_when_idle_s); returns the exit code.
  int serve();
  RunEnd run_claimed(const server::Claim& claim);

 private:
  bool stopping() const { return stop_signal_ != 0; }
  // A run of engine "database" (worker/database_job.cpp): the builder's items one by one, each
  // followed by a checkpoint and a report of its point, then the database file registered.
  RunEnd run_database(const server::Claim& claim,
                      const CaseSpec& spec,
                      const std::string& fingerprint);

  WorkerSettings settings_;
  std::function<std::unique_ptr<RunBackend>()> connect_;
  std::unique_ptr<RunBackend> backend_;
  const volatile std::sig_atomic_t& stop_signal_;
};

}  // namespace rollsim::worker
