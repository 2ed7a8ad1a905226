// SPDX-License-Identifier: MIT
#include "store/slurm_jobs.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <regex>

#include "store/json_or_null.hpp"

namespace rollsim::server {
namespace {

std::optional<std::int64_t> to_id(std::string_view text) {
  std::int64_t id = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), id);
  if (error != std::errc() || end != text.data() + text.size() || id <= 0) return std::nullopt;
  return id;
}

std::string_view trim(std::string_view s) {
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

// The pattern of a job's worker names in SQL LIKE: NODE/job-<id>:PID.
std::string worker_pattern(std::int64_t job_id) { return "%/job-" + std::to_string(job_id) + ":%"; }

SlurmJob job_of(Statement& s) {
  return {s.int64(0),
          s.text(1),
          s.int64(2) != 0,
          s.real(3),
          s.opt_real(4),
          s.opt_real(5),
          s.opt_real(6)};
}

constexpr const char* kJobColumns =
    "job_id, state, active, submitted_at, ended_at, term_sent_at, killed_at";

}  // namespace

std::optional<std::int64_t> parse_sbatch_job_id(std::string_view out) {
  out = trim(out);
  return to_id(out.substr(0, out.find(';')));
}

std::vector<SlurmQueueEntry> parse_squeue(std::string_view out) {
  std::vector<SlurmQueueEntry> entries;
  while (!out.empty()) {
    const std::size_t eol = std::min(out.find('\n'), out.size());
    std::string_view line = trim(out.substr(0, eol));
    out.remove_prefix(std::min(eol + 1, out.size()));
    const std::size_t a = line.find(' ');
    if (a == std::string_view::npos) continue;
    const std::size_t b = line.find(' ', a + 1);
    const std::optional<std::int64_t> id = to_id(line.substr(0, a));
    if (!id) continue;
    SlurmQueueEntry e{*id, std::string(line.substr(a + 1, b == line.npos ? b : b - a - 1)), ""};
    // squeue prints an empty comment as (null).
    if (b != std::string_view::npos && trim(line.substr(b + 1)) != "(null)") {
      e.comment = trim(line.substr(b + 1));
    }
    entries.push_back(std::move(e));
  }
  return entries;
}

std::optional<std::string> parse_scontrol_state(std::string_view out) {
  static const std::regex kState(R"((?:^|\s)JobState=(\S+))");
  std::match_results<std::string_view::const_iterator> m;
  if (!std::regex_search(out.begin(), out.end(), m, kState)) return std::nullopt;
  return m[1].str();
}

bool slurm_state_is_live(std::string_view state) {
  // Slurm's end states (squeue(1), JOB STATE CODES), and GONE: Slurm has forgotten the job.
  static constexpr std::array<std::string_view, 11> kEnded = {"BOOT_FAIL",
                                                              "CANCELLED",
                                                              "COMPLETED",
                                                              "DEADLINE",
                                                              "FAILED",
                                                              "NODE_FAIL",
                                                              "OUT_OF_MEMORY",
                                                              "PREEMPTED",
                                                              "REVOKED",
                                                              "TIMEOUT",
                                                              "GONE"};
  return std::find(kEnded.begin(), kEnded.end(), state) == kEnded.end();
}

bool slurm_state_may_claim(std::string_view state) {
  return slurm_state_is_live(state) && state != "COMPLETING" && state != "SIGNALING" &&
         state != "STAGE_OUT";
}

std::optional<std::int64_t> slurm_job_of_worker(std::string_view worker) {
  const std::size_t at = worker.rfind("/job-");
  if (at == std::string_view::npos) return std::nullopt;
  std::string_view rest = worker.substr(at + 5);
  return to_id(rest.substr(0, rest.find(':')));
}

int slurm_jobs_to_submit(int queued_runs, int idle_jobs, int live_jobs, int max_jobs) {
  return std::max(0, std::min(queued_runs - idle_jobs, max_jobs - live_jobs));
}

void SlurmJobStore::add(std::int64_t job_id, const std::string& state, double now) {
  Statement s(db_,
              "INSERT INTO slurm_jobs (job_id, state, active, submitted_at, updated_at) "
              "VALUES (?1, ?2, 1, ?3, ?3) ON CONFLICT (job_id) DO NOTHING");
  s.bind(1, job_id).bind(2, state).bind(3, now).run();
}

void SlurmJobStore::set_state(std::int64_t job_id, const std::string& state, double now) {
  const bool live = slurm_state_is_live(state);
  Statement s(db_,
              "UPDATE slurm_jobs SET state = ?1, active = ?2, updated_at = ?3, "
              "ended_at = CASE WHEN ?2 = 0 THEN coalesce(ended_at, ?3) END WHERE job_id = ?4");
  s.bind(1, state).bind(2, live ? 1 : 0).bind(3, now).bind(4, job_id).run();
}

void SlurmJobStore::mark_term_sent(std::int64_t job_id, double now) {
  Statement s(db_, "UPDATE slurm_jobs SET term_sent_at = ?1, updated_at = ?1 WHERE job_id = ?2");
  s.bind(1, now).bind(2, job_id).run();
}

void SlurmJobStore::mark_killed(std::int64_t job_id, double now) {
  Statement s(db_, "UPDATE slurm_jobs SET killed_at = ?1, updated_at = ?1 WHERE job_id = ?2");
  s.bind(1, now).bind(2, job_id).run();
}

std::vector<SlurmJob> SlurmJobStore::live_jobs() {
  Statement s(
      db_,
      std::string("SELECT ") + kJobColumns + " FROM slurm_jobs WHERE active = 1 ORDER BY job_id");
  std::vector<SlurmJob> jobs;
  while (s.step()) jobs.push_back(job_of(s));
  return jobs;
}

SlurmQueueView SlurmJobStore::view() {
  // One read transaction: a run claimed in between would count both as queued and as held.
  db_.exec("BEGIN");
  try {
    SlurmQueueView v;
    Statement q(db_, "SELECT count(*) FROM runs WHERE state = 'queued'");
    q.step();
    v.queued_runs = static_cast<int>(q.int64(0));
    v.live_jobs = live_jobs();
    Statement r(db_, "SELECT worker FROM runs WHERE state = 'running' AND worker IS NOT NULL");
    while (r.step()) {
      if (auto job = slurm_job_of_worker(r.text(0))) v.busy_jobs.push_back(*job);
    }
    Statement c(db_, "SELECT 1 FROM attempts WHERE result = 'cancelled' AND worker LIKE ? LIMIT 1");
    for (const SlurmJob& job : v.live_jobs) {
      if (job.term_sent_at) continue;
      c.reset();
      c.bind(1, worker_pattern(job.job_id));
      if (c.step()) v.cancelled_jobs.push_back(job.job_id);
    }
    db_.exec("COMMIT");
    return v;
  } catch (...) {
    db_.exec("ROLLBACK");
    throw;
  }
}

nlohmann::json SlurmJobStore::jobs_json() {
  Statement s(db_, std::string("SELECT ") + kJobColumns + " FROM slurm_jobs ORDER BY job_id DESC");
  Statement a(db_, "SELECT DISTINCT run_id FROM attempts WHERE worker LIKE ? ORDER BY run_id");
  nlohmann::json jobs = nlohmann::json::array();
  while (s.step()) {
    const SlurmJob job = job_of(s);
    nlohmann::json runs = nlohmann::json::array();
    a.reset();
    a.bind(1, worker_pattern(job.job_id));
    while (a.step()) runs.push_back(a.int64(0));
    jobs.push_back({{"job_id", job.job_id},
                    {"state", job.state},
                    {"live", job.live},
                    {"submitted_at", job.submitted_at},
                    {"ended_at", json_or_null(job.ended_at)},
                    {"term_sent_at", json_or_null(job.term_sent_at)},
                    {"killed_at", json_or_null(job.killed_at)},
                    {"runs", runs}});
  }
  return jobs;
}

}  // namespace rollsim::server
