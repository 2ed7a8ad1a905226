// SPDX-License-Identifier: MIT
// The run queue (service.md, "Runs and the queue"): claims with a lease, heartbeats, release,
// attempts spent on infrastructure failures up to `dead`, and the users' actions (cancel,
// resume, re-queue). Every write a worker makes carries its lease and changes nothing once the
// lease has gone to another worker (fencing).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "store/db.hpp"

namespace rollsim::server {

struct Lease {
  std::int64_t run_id = 0;
  std::string token;
};

struct Claim {
  Lease lease;
  std::string case_json;  // the resolved case
  std::string fingerprint;
  std::string engine;
  int attempts = 0;  // spent before this claim
};

struct QueueSettings {
  double lease_s = 60.0;  // a claim or heartbeat holds the run this long
  int max_attempts = 3;   // infrastructure failures before a run is dead

  // Throws std::invalid_argument naming the field.
  void validate() const;
};

// True while `lease` is the run's current lease (state running, same token). Called inside the
// transaction of every fenced write.
bool lease_holds(Db& db, const Lease& lease);

// The study a run belongs to (for its events); nullopt if there is no such run.
std::optional<std::int64_t> study_of_run(Db& db, std::int64_t run_id);

class JobQueue {
 public:
  JobQueue(Db& db, QueueSettings settings);

  // Expired leases go back to the queue first (one attempt spent each); then the oldest queued
  // run, if any, becomes `running` under a new lease held by `worker`.
  std::optional<Claim> claim(const std::string& worker);
  // Extends the lease; false if it is no longer held (the worker must stop).
  bool heartbeat(const Lease& lease);
  // The worker stops without failing (SIGTERM): back to `queued`, no attempt spent.
  bool release(const Lease& lease);
  // An infrastructure failure (an I/O error, a crash): one attempt spent, then `queued` again
  // or `dead` at max_attempts.
  bool fail_attempt(const Lease& lease, const std::string& error);
  // The run cannot be run as it stands (e.g. its case is refused by this build): `failed`.
  bool fail_run(const Lease& lease, const std::string& error);
  // Puts runs whose lease expired before `now` back to the queue (or dead); returns how many.
  int expire_leases(double now);

  // The users' actions; each returns the runs it changed. A cancelled running run's worker
  // finds its lease gone at its next write.
  int cancel_run(std::int64_t run_id);
  int cancel_study(std::int64_t study_id);
  // Re-queues the study's cancelled runs (they have no result); others are left alone.
  int resume_study(std::int64_t study_id);
  // A dead run gets a fresh set of attempts.
  int requeue_dead(std::int64_t run_id);

  const QueueSettings& settings() const { return settings_; }

 private:
  // Ends the attempt of `lease` with `result`.
  void end_attempt(const std::string& token, std::string_view result, const std::string& error);

  Db& db_;
  QueueSettings settings_;
};

}  // namespace rollsim::server
