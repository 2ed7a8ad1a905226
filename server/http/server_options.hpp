// SPDX-License-Identifier: MIT
// rollsim-server's settings (its command line), checked once.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace rollsim::server {

// `--executor slurm`: the workers are Slurm jobs from scripts/slurm/workers.sbatch, one worker
// each, submitted while runs are queued. Empty strings and 0 leave sbatch's (the template's)
// own choice.
struct SlurmOptions {
  std::string partition;                  // sbatch --partition
  std::string account;                    // sbatch --account
  std::string time;                       // sbatch --time, e.g. 12:00:00
  int cpus_per_task = 0;                  // sbatch --cpus-per-task: the run's OpenMP threads
  std::string mem;                        // sbatch --mem, e.g. 4G
  std::string worker = "rollsim-worker";  // the worker binary's path on the nodes
  std::vector<std::string> sbatch_args;   // more sbatch options, each one argument
  int max_jobs = 8;                       // live jobs (pending or running) at most
  double idle_s = 300.0;                  // a worker's --exit-when-idle
  std::string script;                     // the batch script (scripts/slurm/workers.sbatch)
  std::string server_url;                 // how the nodes reach the server ("": from --bind)
  double poll_s = 10.0;                   // between reconciliations with squeue
  double cancel_grace_s = 120.0;          // SIGTERM to a cancelled run's job, then scancel
};

struct ServerOptions {
  std::string db;                        // the study database (SQLite file)
  std::string data;                      // run directories and worker logs
  std::string bind = "127.0.0.1";        // a non-loopback address needs a token
  int port = 8080;                       // 0: any free port (printed at start)
  std::string executor = "local";        // local (--workers N) | slurm
  int workers = 0;                       // local worker processes to supervise
  SlurmOptions slurm;                    // with --executor slurm
  std::string token;                     // bearer token required for writes ("" : none)
  std::string web_dir;                   // the page served at /
  std::string studies_dir;               // the bundled studies offered by the API
  std::string worker_binary;             // rollsim-worker
  std::vector<std::string> worker_args;  // passed on to each worker (e.g. --heartbeat 1)
  double lease_s = 60.0;                 // lease of a claim
  int max_attempts = 3;                  // infrastructure failures before a run is dead
  std::size_t body_limit = 1 << 20;      // largest request body [bytes] but an upload's
  int max_event_streams = 16;            // concurrent SSE clients; 503 beyond
  int max_connections = 128;             // connections served at once; 503 beyond
  int max_connections_per_client = 32;   // from one address at once; 429 beyond
  double header_timeout_s = 5.0;         // for a request's line and headers; then 408
  double read_timeout_s = 10.0;          // the longest pause in a request body; then 408
  // The largest checkpoint upload [bytes]: a remote worker's files travel through the server.
  std::size_t checkpoint_limit = 1 << 30;

  // Throws std::invalid_argument naming the option.
  void validate() const;
};

}  // namespace rollsim::server
