// SPDX-License-Identifier: MIT
#include "store/job_queue.hpp"

#include <cstdio>
#include <random>
#include <stdexcept>
#include <vector>

#include "store/events.hpp"

namespace rollsim::server {
namespace {

// 128 random bits as hex: unguessable, so a lease cannot be forged by counting.
std::string new_token() {
  std::random_device device;
  std::string token;
  for (int n = 0; n < 4; ++n) {
    char part[9];
    std::snprintf(part, sizeof part, "%08x", static_cast<unsigned>(device()));
    token += part;
  }
  return token;
}

}  // namespace

std::optional<std::int64_t> study_of_run(Db& db, std::int64_t run_id) {
  Statement s(db, "SELECT study_id FROM runs WHERE id = ?");
  s.bind(1, run_id);
  return s.step() ? std::optional(s.int64(0)) : std::nullopt;
}

void QueueSettings::validate() const {
  if (!(lease_s > 0.0)) throw std::invalid_argument("lease_s: must be positive");
  if (max_attempts < 1) throw std::invalid_argument("max_attempts: must be at least 1");
}

bool lease_holds(Db& db, const Lease& lease) {
  Statement s(db, "SELECT 1 FROM runs WHERE id = ? AND lease_token = ? AND state = 'running'");
  s.bind(1, lease.run_id).bind(2, lease.token);
  return s.step();
}

JobQueue::JobQueue(Db& db, QueueSettings settings) : db_(db), settings_(settings) {
  settings_.validate();
}

std::optional<Claim> JobQueue::claim(const std::string& worker) {
  Transaction t(db_);
  const double now = now_s();
  expire_leases(now);
  const std::string token = new_token();
  Statement s(db_,
              "UPDATE runs SET state = 'running', lease_token = ?1, lease_expires = ?2, "
              "worker = ?3, started_at = coalesce(started_at, ?4), updated_at = ?4, error = NULL "
              "WHERE id = (SELECT id FROM runs WHERE state = 'queued' ORDER BY id LIMIT 1) "
              "RETURNING id, study_id, case_json, fingerprint, engine, attempts");
  s.bind(1, token).bind(2, now + settings_.lease_s).bind(3, worker).bind(4, now);
  if (!s.step()) return std::nullopt;
  Claim c{{s.int64(0), token}, s.text(2), s.text(3), s.text(4), static_cast<int>(s.int64(5))};
  const std::int64_t study_id = s.int64(1);
  s.run();
  Statement a(db_,
              "INSERT INTO attempts (run_id, lease_token, worker, started_at) VALUES (?,?,?,?)");
  a.bind(1, c.lease.run_id).bind(2, token).bind(3, worker).bind(4, now).run();
  append_event(db_, "run.started", study_id, c.lease.run_id, {{"worker", worker}});
  t.commit();
  return c;
}

bool JobQueue::heartbeat(const Lease& lease) {
  Statement s(db_,
              "UPDATE runs SET lease_expires = ? "
              "WHERE id = ? AND lease_token = ? AND state = 'running'");
  s.bind(1, now_s() + settings_.lease_s).bind(2, lease.run_id).bind(3, lease.token);
  return s.run() == 1;
}

void JobQueue::end_attempt(const std::string& token,
                           std::string_view result,
                           const std::string& error) {
  Statement s(db_,
              "UPDATE attempts SET ended_at = ?, result = ?, error = ? "
              "WHERE lease_token = ? AND result = 'running'");
  s.bind(1, now_s()).bind(2, result).bind(4, token);
  if (error.empty()) {
    s.bind(3, nullptr);
  } else {
    s.bind(3, error);
  }
  s.run();
}

bool JobQueue::release(const Lease& lease) {
  Transaction t(db_);
  Statement s(db_,
              "UPDATE runs SET state = 'queued', lease_token = NULL, lease_expires = NULL, "
              "worker = NULL, eta_s = NULL, updated_at = ? "
              "WHERE id = ? AND lease_token = ? AND state = 'running'");
  s.bind(1, now_s()).bind(2, lease.run_id).bind(3, lease.token);
  if (s.run() != 1) return false;
  end_attempt(lease.token, "released", "");
  append_event(db_, "run.released", study_of_run(db_, lease.run_id), lease.run_id, {});
  t.commit();
  return true;
}

bool JobQueue::fail_attempt(const Lease& lease, const std::string& error) {
  Transaction t(db_);
  Statement s(db_,
              "UPDATE runs SET attempts = attempts + 1, "
              "state = CASE WHEN attempts + 1 >= max_attempts THEN 'dead' ELSE 'queued' END, "
              "lease_token = NULL, lease_expires = NULL, worker = NULL, eta_s = NULL, error = ?, "
              "updated_at = ? WHERE id = ? AND lease_token = ? AND state = 'running' "
              "RETURNING state");
  s.bind(1, error).bind(2, now_s()).bind(3, lease.run_id).bind(4, lease.token);
  if (!s.step()) return false;
  const std::string state = s.text(0);
  s.run();
  end_attempt(lease.token, "error", error);
  append_event(db_,
               state == "dead" ? "run.dead" : "run.retry",
               study_of_run(db_, lease.run_id),
               lease.run_id,
               {{"error", error}});
  t.commit();
  return true;
}

bool JobQueue::fail_run(const Lease& lease, const std::string& error) {
  Transaction t(db_);
  Statement s(db_,
              "UPDATE runs SET state = 'failed', lease_token = NULL, lease_expires = NULL, "
              "eta_s = NULL, error = ?1, finished_at = ?2, updated_at = ?2 "
              "WHERE id = ?3 AND lease_token = ?4 AND state = 'running'");
  s.bind(1, error).bind(2, now_s()).bind(3, lease.run_id).bind(4, lease.token);
  if (s.run() != 1) return false;
  end_attempt(lease.token, "failed", error);
  append_event(
      db_, "run.failed", study_of_run(db_, lease.run_id), lease.run_id, {{"error", error}});
  t.commit();
  return true;
}

int JobQueue::expire_leases(double now) {
  Statement s(db_,
              "UPDATE runs SET attempts = attempts + 1, "
              "state = CASE WHEN attempts + 1 >= max_attempts THEN 'dead' ELSE 'queued' END, "
              "lease_token = NULL, lease_expires = NULL, worker = NULL, eta_s = NULL, "
              "error = 'lease expired', updated_at = ?1 "
              "WHERE state = 'running' AND lease_expires < ?1 "
              "RETURNING id, study_id, state, (SELECT lease_token FROM attempts "
              "WHERE attempts.run_id = runs.id AND result = 'running')");
  s.bind(1, now);
  struct Expired {
    std::int64_t run_id, study_id;
    std::string state;
    std::optional<std::string> token;
  };
  std::vector<Expired> expired;
  while (s.step()) expired.push_back({s.int64(0), s.int64(1), s.text(2), s.opt_text(3)});
  for (const Expired& e : expired) {
    if (e.token) end_attempt(*e.token, "expired", "lease expired");
    append_event(db_,
                 e.state == "dead" ? "run.dead" : "run.expired",
                 e.study_id,
                 e.run_id,
                 {{"error", "lease expired"}});
  }
  return static_cast<int>(expired.size());
}

int JobQueue::cancel_run(std::int64_t run_id) {
  Transaction t(db_);
  Statement s(db_,
              "UPDATE runs SET state = 'cancelled', lease_token = NULL, lease_expires = NULL, "
              "eta_s = NULL, finished_at = ?1, updated_at = ?1 "
              "WHERE id = ?2 AND state IN ('queued', 'running') RETURNING study_id");
  s.bind(1, now_s()).bind(2, run_id);
  if (!s.step()) return 0;
  const std::int64_t study_id = s.int64(0);
  s.run();
  Statement a(db_,
              "UPDATE attempts SET ended_at = ?, result = 'cancelled' "
              "WHERE run_id = ? AND result = 'running'");
  a.bind(1, now_s()).bind(2, run_id).run();
  append_event(db_, "run.cancelled", study_id, run_id, {});
  t.commit();
  return 1;
}

int JobQueue::cancel_study(std::int64_t study_id) {
  std::vector<std::int64_t> runs;
  {
    Statement s(db_,
                "SELECT id FROM runs WHERE study_id = ? AND state IN ('queued', 'running') "
                "ORDER BY id");
    s.bind(1, study_id);
    while (s.step()) runs.push_back(s.int64(0));
  }
  int changed = 0;
  for (std::int64_t id : runs) changed += cancel_run(id);
  Transaction t(db_);
  Statement s(db_, "UPDATE studies SET cancelled = 1 WHERE id = ?");
  s.bind(1, study_id).run();
  append_event(db_, "study.cancelled", study_id, std::nullopt, {{"runs", changed}});
  t.commit();
  return changed;
}

int JobQueue::resume_study(std::int64_t study_id) {
  Transaction t(db_);
  Statement s(db_,
              "UPDATE runs SET state = 'queued', finished_at = NULL, updated_at = ? "
              "WHERE study_id = ? AND state = 'cancelled'");
  s.bind(1, now_s()).bind(2, study_id);
  const int changed = s.run();
  Statement u(db_, "UPDATE studies SET cancelled = 0 WHERE id = ?");
  u.bind(1, study_id).run();
  append_event(db_, "study.resumed", study_id, std::nullopt, {{"runs", changed}});
  t.commit();
  return changed;
}

int JobQueue::requeue_dead(std::int64_t run_id) {
  Transaction t(db_);
  Statement s(db_,
              "UPDATE runs SET state = 'queued', attempts = 0, error = NULL, updated_at = ? "
              "WHERE id = ? AND state = 'dead' RETURNING study_id");
  s.bind(1, now_s()).bind(2, run_id);
  if (!s.step()) return 0;
  const std::int64_t study_id = s.int64(0);
  s.run();
  append_event(db_, "run.requeued", study_id, run_id, {});
  t.commit();
  return 1;
}

}  // namespace rollsim::server
