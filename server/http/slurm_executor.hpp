// SPDX-License-Identifier: MIT
// `rollsim-server --executor slurm`: keeps Slurm jobs of workers (scripts/slurm/workers.sbatch,
// one rollsim-worker each, talking to this server's REST API) in step with the queue, through
// Slurm's own commands. Each round, at start-up and every --slurm-poll seconds, it reads the
// jobs' states from squeue (scontrol for one squeue no longer lists), adopts the jobs that
// squeue shows with this database's comment but the table lacks (a server killed between sbatch
// and its record), sends SIGTERM to the batch shell of a job whose run was cancelled and
// scancels it after the grace period, and submits jobs for the queued runs that no job can
// take. Its record is the slurm_jobs table, so a restarted server carries on where it left off.
#pragma once

#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "http/server_options.hpp"
#include "store/db.hpp"

namespace rollsim::server {

class SlurmExecutor {
 public:
  // `server_url`: the server as the nodes reach it. Starts the rounds at once.
  SlurmExecutor(const ServerOptions& options, std::string server_url);
  ~SlurmExecutor();  // stop()
  SlurmExecutor(const SlurmExecutor&) = delete;
  SlurmExecutor& operator=(const SlurmExecutor&) = delete;

  // Ends the rounds. The jobs run on: their workers resume talking to the server when it is
  // back, or end when idle.
  void stop();

 private:
  void loop();
  void round(Db& db);
  void update_states(Db& db);
  void signal_cancelled(Db& db);
  int submit(Db& db);  // returns the jobs submitted

  const ServerOptions& options_;
  std::string server_url_;
  std::string comment_;  // sbatch --comment: the jobs of this database
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  bool first_round_ = true;
  std::thread thread_;
};

}  // namespace rollsim::server
