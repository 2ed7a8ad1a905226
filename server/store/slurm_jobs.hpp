// SPDX-License-Identifier: MIT
// The Slurm jobs of `rollsim-server --executor slurm` (table slurm_jobs), and the text of the
// Slurm commands that the executor reads: what sbatch, squeue and scontrol print, and the worker
// name NODE/job-<id> that ties a run's attempts to the job that made them. Pure functions where
// they can be, so that they are tested without a cluster.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "store/db.hpp"

namespace rollsim::server {

// A job as squeue shows it.
struct SlurmQueueEntry {
  std::int64_t job_id = 0;
  std::string state;    // JobState: PENDING, RUNNING, COMPLETING, ...
  std::string comment;  // what sbatch --comment gave it ("" : none)
};

// The job id that `sbatch --parsable` prints ("ID" or "ID;CLUSTER"); nullopt if there is none.
std::optional<std::int64_t> parse_sbatch_job_id(std::string_view out);
// The lines of `squeue --noheader --format=kSqueueFormat`; array tasks (ID_TASK) and lines
// that are not a job are skipped: the server submits no arrays.
inline constexpr const char* kSqueueFormat = "%i %T %k";
std::vector<SlurmQueueEntry> parse_squeue(std::string_view out);
// JobState from `scontrol show job --oneliner ID`; nullopt if it shows none.
std::optional<std::string> parse_scontrol_state(std::string_view out);
// Whether a job in `state` is still in Slurm's queue: it may run or is still running.
bool slurm_state_is_live(std::string_view state);
// Whether a live job may still claim a run: not ending (COMPLETING, SIGNALING, ...).
bool slurm_state_may_claim(std::string_view state);
// The job of a worker named by workers.sbatch, NODE/job-<id> (":PID" after it, as the worker
// adds); nullopt for any other worker.
std::optional<std::int64_t> slurm_job_of_worker(std::string_view worker);
// How many jobs to submit: one per queued run that no job can take (a job that is pending, or
// running without a run, will claim one), within `max_jobs` live jobs at once.
int slurm_jobs_to_submit(int queued_runs, int idle_jobs, int live_jobs, int max_jobs);

struct SlurmJob {
  std::int64_t job_id = 0;
  std::string state;
  bool live = true;
  double submitted_at = 0.0;
  std::optional<double> ended_at;
  std::optional<double> term_sent_at;
  std::optional<double> killed_at;
};

// What the executor decides from: the queue and the live jobs, read in one transaction.
struct SlurmQueueView {
  int queued_runs = 0;
  std::vector<SlurmJob> live_jobs;
  std::vector<std::int64_t> busy_jobs;       // live jobs whose worker holds a running run
  std::vector<std::int64_t> cancelled_jobs;  // live jobs not yet signalled that held a
                                             // run that was cancelled
};

class SlurmJobStore {
 public:
  explicit SlurmJobStore(Db& db) : db_(db) {}

  // A job just submitted or found in squeue; a known one is left as it is.
  void add(std::int64_t job_id, const std::string& state, double now);
  // Slurm's state of a job; a state that is not live ends it (ended_at now, once).
  void set_state(std::int64_t job_id, const std::string& state, double now);
  void mark_term_sent(std::int64_t job_id, double now);
  void mark_killed(std::int64_t job_id, double now);

  std::vector<SlurmJob> live_jobs();
  SlurmQueueView view();
  // Every job, newest first, each with the runs it claimed (from its worker's attempts).
  nlohmann::json jobs_json();

 private:
  Db& db_;
};

}  // namespace rollsim::server
