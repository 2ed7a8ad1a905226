// SPDX-License-Identifier: MIT
// The study database's semantics (service.md): migrations, submission and idempotency, the
// claim order, leases and their fencing, expiry spending attempts up to dead, release without
// spending one, the users' actions, history rows with checkpoint registrations, stored
// exactly and discarded beyond a resumed checkpoint, database points with all their breakdown
// criteria, also in a database migrated from before points kept them, and the online backup.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "../solver/scratch_files.hpp"
#include "io/sha256.hpp"
#include "store/backup.hpp"
#include "store/db.hpp"
#include "store/events.hpp"
#include "store/job_queue.hpp"
#include "store/result_store.hpp"
#include "store/steady_solutions.hpp"
#include "store/study_expander.hpp"
#include "store/study_store.hpp"

namespace rollsim::server {
namespace {

using nlohmann::json;

// Two runs of the tiny grid, differing in vis4.
Study tiny_study(const std::string& name = "tiny") {
  return expand_study({{"name", name},
                       {"case", {{"grid", {{"preset", "tiny"}}}, {"time", {{"tau_end", 10.0}}}}},
                       {"method",
                        {{"type", "list"},
                         {"variables", {{{"path", "numerics.dissipation.vis4"}}}},
                         {"list_of_points", {{2.0}, {1.75}}}}}});
}

class Store : public ::testing::Test {
 protected:
  Store() : db_(scratch_.file("study.sqlite")) { migrate(db_); }

  std::string state_of(std::int64_t run_id) {
    Statement s(db_, "SELECT state FROM runs WHERE id = ?");
    s.bind(1, run_id);
    EXPECT_TRUE(s.step());
    return s.text(0);
  }
  std::int64_t attempts_of(std::int64_t run_id) {
    Statement s(db_, "SELECT attempts FROM runs WHERE id = ?");
    s.bind(1, run_id);
    EXPECT_TRUE(s.step());
    return s.int64(0);
  }
  void expire(std::int64_t run_id) {
    Statement s(db_, "UPDATE runs SET lease_expires = ? WHERE id = ?");
    s.bind(1, now_s() - 1.0).bind(2, run_id).run();
  }
  std::int64_t submit_tiny() {
    return StudyStore(db_).submit(tiny_study(), std::nullopt, 2).study_id;
  }

  testing::ScratchDirectory scratch_;
  Db db_;
  QueueSettings settings_{60.0, 2};
};

flow::StepRecord row(int step) {
  flow::StepRecord r;
  r.step = step;
  r.tau = 0.5 * step;
  r.phi_deg = std::sqrt(2.0) * step;  // not a short decimal: the store must keep every bit
  r.dphi_dtau = 1.0 / 3.0;
  r.Cl = -std::numeric_limits<double>::denorm_min();
  r.inner_cycles = 7;
  if (step % 2 == 0) r.breakdown_port_x = 0.85;
  return r;
}

TEST_F(Store, MigrationsAreRecordedAndApplyOnce) {
  Statement v(db_, "PRAGMA user_version");
  ASSERT_TRUE(v.step());
  EXPECT_EQ(v.int64(0), 5);
  v.reset();
  EXPECT_EQ(migrate(db_), 5);  // a second start changes nothing
  Statement strict(db_, "SELECT count(*) FROM pragma_table_list WHERE strict = 1");
  ASSERT_TRUE(strict.step());
  EXPECT_GE(strict.int64(0), 9) << "every table is STRICT";
  db_.exec("PRAGMA user_version = 99");
  EXPECT_THROW(migrate(db_), std::runtime_error) << "a newer database is refused";
}

TEST_F(Store, ConnectionsUseWalAndForeignKeys) {
  Statement mode(db_, "PRAGMA journal_mode");
  ASSERT_TRUE(mode.step());
  EXPECT_EQ(mode.text(0), "wal");
  Statement fk(db_, "PRAGMA foreign_keys");
  ASSERT_TRUE(fk.step());
  EXPECT_EQ(fk.int64(0), 1);
  EXPECT_THROW(db_.exec("INSERT INTO checkpoints (run_id, step, tau, path, sha256, bytes, "
                        "created_at) VALUES (999, 0, 0, 'x', 'y', 0, 0)"),
               std::runtime_error);
}

TEST_F(Store, SubmissionIsIdempotentByKey) {
  StudyStore studies(db_);
  const Submission first = studies.submit(tiny_study(), std::string("key-1"), 3);
  const Submission again = studies.submit(tiny_study(), std::string("key-1"), 3);
  EXPECT_TRUE(first.created);
  EXPECT_FALSE(again.created);
  EXPECT_EQ(again.study_id, first.study_id);
  const Submission other = studies.submit(tiny_study(), std::nullopt, 3);
  EXPECT_NE(other.study_id, first.study_id);
  const json s = *studies.study(first.study_id);
  EXPECT_EQ(s.at("runs_total"), 2);
  EXPECT_EQ(s.at("counts").at("queued"), 2);
  EXPECT_EQ(s.at("variables"), json({"numerics.dissipation.vis4"}));
  Statement runs(db_, "SELECT count(*) FROM runs");
  ASSERT_TRUE(runs.step());
  EXPECT_EQ(runs.int64(0), 4) << "the repeated key queued nothing";
}

TEST_F(Store, ClaimsTakeTheOldestQueuedRunOnce) {
  submit_tiny();
  JobQueue queue(db_, settings_);
  const auto a = queue.claim("w1");
  const auto b = queue.claim("w2");
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->lease.run_id, 1);
  EXPECT_EQ(b->lease.run_id, 2);
  EXPECT_NE(a->lease.token, b->lease.token);
  EXPECT_FALSE(queue.claim("w3")) << "nothing left";
  EXPECT_EQ(state_of(1), "running");
  EXPECT_EQ(json::parse(a->case_json).at("numerics").at("dissipation").at("vis4"), 2.0);
}

TEST_F(Store, AStaleLeaseChangesNothing) {
  submit_tiny();
  JobQueue queue(db_, settings_);
  ResultStore results(db_);
  const Claim first = *queue.claim("w1");
  expire(1);
  const Claim second = *queue.claim("w2");  // the expired run, claimed again
  ASSERT_EQ(second.lease.run_id, 1);
  EXPECT_EQ(attempts_of(1), 1) << "the expiry spent one attempt";
  ProgressReport report;
  report.rows = {row(0)};
  EXPECT_FALSE(results.report(first.lease, report, 60.0));
  EXPECT_FALSE(queue.heartbeat(first.lease));
  EXPECT_FALSE(queue.release(first.lease));
  EXPECT_FALSE(results.complete(first.lease, {}));
  EXPECT_FALSE(results.discard_after(first.lease, -1));
  EXPECT_TRUE(results.history(1).empty());
  EXPECT_EQ(state_of(1), "running");
  EXPECT_TRUE(results.report(second.lease, report, 60.0));
  EXPECT_EQ(results.history(1).size(), 1u);
}

TEST_F(Store, ExpiredLeasesSpendAttemptsUntilDead) {
  submit_tiny();
  JobQueue queue(db_, settings_);  // max_attempts 2
  ASSERT_TRUE(queue.claim("w1"));
  expire(1);
  EXPECT_EQ(queue.expire_leases(now_s()), 1);
  EXPECT_EQ(state_of(1), "queued");
  ASSERT_EQ(queue.claim("w1")->lease.run_id, 1);
  expire(1);
  EXPECT_EQ(queue.expire_leases(now_s()), 1);
  EXPECT_EQ(state_of(1), "dead");
  EXPECT_EQ(attempts_of(1), 2);
  EXPECT_EQ(queue.requeue_dead(1), 1);
  EXPECT_EQ(state_of(1), "queued");
  EXPECT_EQ(attempts_of(1), 0);
  EXPECT_EQ(queue.requeue_dead(2), 0) << "only a dead run";
  Statement a(db_, "SELECT result FROM attempts WHERE run_id = 1 ORDER BY id");
  std::vector<std::string> results;
  while (a.step()) results.push_back(a.text(0));
  EXPECT_EQ(results, (std::vector<std::string>{"expired", "expired"}));
}

TEST_F(Store, ReleaseSpendsNoAttemptAndHeartbeatsExtendTheLease) {
  submit_tiny();
  JobQueue queue(db_, {0.5, 2});
  const Claim c = *queue.claim("w1");
  EXPECT_TRUE(queue.heartbeat(c.lease));
  EXPECT_EQ(queue.expire_leases(now_s()), 0) << "just extended";
  EXPECT_TRUE(queue.release(c.lease));
  EXPECT_EQ(state_of(1), "queued");
  EXPECT_EQ(attempts_of(1), 0);
  const Claim d = *queue.claim("w1");
  EXPECT_EQ(d.lease.run_id, 1) << "the released run is the oldest queued";
  EXPECT_TRUE(queue.fail_attempt(d.lease, "disk full"));
  EXPECT_EQ(attempts_of(1), 1);
  EXPECT_EQ(state_of(1), "queued");
  const Claim e = *queue.claim("w1");
  EXPECT_TRUE(queue.fail_run(e.lease, "case refused"));
  EXPECT_EQ(state_of(1), "failed");
}

TEST_F(Store, CancelAndResumeAStudy) {
  const std::int64_t study = submit_tiny();
  JobQueue queue(db_, settings_);
  const Claim running = *queue.claim("w1");
  EXPECT_EQ(queue.cancel_study(study), 2);
  EXPECT_EQ(state_of(1), "cancelled");
  EXPECT_EQ(state_of(2), "cancelled");
  EXPECT_FALSE(queue.heartbeat(running.lease)) << "the worker finds its lease gone";
  EXPECT_FALSE(queue.claim("w1"));
  EXPECT_EQ(queue.resume_study(study), 2);
  EXPECT_EQ(state_of(1), "queued");
  ResultStore results(db_);
  const Claim again = *queue.claim("w1");
  EXPECT_TRUE(results.complete(again.lease, {}));
  EXPECT_EQ(queue.cancel_study(study), 1) << "a succeeded run stays succeeded";
  EXPECT_EQ(queue.resume_study(study), 1);
  EXPECT_EQ(state_of(1), "succeeded");
  EXPECT_EQ(queue.cancel_run(1), 0);
}

TEST_F(Store, HistoryRowsAreStoredBitForBitAndDiscardedBeyondAResumedCheckpoint) {
  submit_tiny();
  JobQueue queue(db_, settings_);
  ResultStore results(db_);
  const Claim c = *queue.claim("w1");
  ProgressReport first;
  for (int step = 0; step <= 10; ++step) first.rows.push_back(row(step));
  first.checkpoint = CheckpointRow{10, 5.0, "/runs/1/step-10.h5", "abc", 100, 0.0};
  first.checkpoint_steps_on_disk = {10};
  ASSERT_TRUE(results.report(c.lease, first, 60.0));
  ProgressReport more;
  for (int step = 11; step <= 14; ++step) more.rows.push_back(row(step));
  ASSERT_TRUE(results.report(c.lease, more, 60.0));
  EXPECT_EQ(results.history(1), [] {
    std::vector<flow::StepRecord> all;
    for (int step = 0; step <= 14; ++step) all.push_back(row(step));
    return all;
  }());
  ProgressReport again;
  again.rows = {row(15)};
  again.checkpoint = CheckpointRow{15, 7.5, "/runs/1/step-15.h5", "def", 100, 0.0};
  again.checkpoint_steps_on_disk = {15, 10};
  ASSERT_TRUE(results.report(c.lease, again, 60.0));
  ASSERT_EQ(results.checkpoints(1).size(), 2u);
  EXPECT_EQ(results.checkpoints(1).front().step, 15) << "newest first";

  // Killed; the next attempt resumes from step 10.
  expire(1);
  const Claim next = *queue.claim("w2");
  ASSERT_TRUE(results.discard_after(next.lease, 10));
  EXPECT_EQ(results.history(1).size(), 11u);
  EXPECT_EQ(results.history(1).back(), row(10));
  ASSERT_EQ(results.checkpoints(1).size(), 1u);
  EXPECT_EQ(results.checkpoints(1).front().step, 10);
  ProgressReport dup;
  dup.rows = {row(10)};
  EXPECT_THROW(results.report(next.lease, dup, 60.0), std::runtime_error) << "no doubled row";
  EXPECT_EQ(results.history(1).size(), 11u) << "the failed report changed nothing";
}

// A run's steady solution is registered under its lease (a start afresh drops it), and a study
// starts from it only as the file in the data directory with the registered SHA-256.
TEST_F(Store, ASteadySolutionIsFoundInTheDataDirectoryWithItsChecksum) {
  submit_tiny();
  JobQueue queue(db_, settings_);
  ResultStore results(db_);
  const std::string data = scratch_.file("data");
  const auto refusal = [&](int run) -> std::string {
    try {
      steady_solution_to_start_from(db_, data, run);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(refusal(9), "run 9 is not a stored run");
  const Claim c = *queue.claim("w1");
  ASSERT_EQ(c.lease.run_id, 1);
  EXPECT_EQ(refusal(1), "run 1 has not succeeded: it is running");
  const std::string path = steady_solution_path(data, 1);
  EXPECT_EQ(path, (std::filesystem::absolute(data) / "runs" / "1" / "steady.h5").string());
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream(path) << "a steady solution";
  const std::string sha = io::sha256_file_hex(path);
  ASSERT_TRUE(results.store_steady_solution(c.lease, path, sha));
  ASSERT_TRUE(results.discard_after(c.lease, -1));
  EXPECT_FALSE(results.steady_solution(1)) << "a start afresh writes it again";
  ASSERT_TRUE(results.store_steady_solution(c.lease, path, sha));
  ASSERT_TRUE(results.complete(c.lease, {}));
  EXPECT_FALSE(results.store_steady_solution(c.lease, path, sha)) << "the lease has ended";
  ASSERT_TRUE(results.steady_solution(1));
  EXPECT_EQ(results.steady_solution(1)->bytes, 17);

  const StoredSteady found = steady_solution_to_start_from(db_, data, 1);
  EXPECT_EQ(found.path, path);
  EXPECT_EQ(found.sha256, sha);
  EXPECT_EQ(found.grid.at("preset"), "tiny");

  const Claim d = *queue.claim("w1");
  ASSERT_TRUE(results.complete(d.lease, {}));
  EXPECT_EQ(refusal(2),
            "run 2 has no stored steady solution (a level-3 run keeps its steady start)");
  std::ofstream(path, std::ios::app) << "!";
  EXPECT_EQ(refusal(1),
            "run 1's steady solution file has changed since it was stored (its SHA-256)");
  std::filesystem::remove(path);
  EXPECT_EQ(refusal(1), "run 1's steady solution file is missing");
  Statement elsewhere(db_, "UPDATE steady_solutions SET path = '/etc/passwd' WHERE run_id = 1");
  elsewhere.run();
  EXPECT_EQ(refusal(1),
            "run 1's steady solution is registered outside this server's data directory");
}

TEST_F(Store, ABackupIsACompleteCopyThatReplacesNoFile) {
  submit_tiny();
  const Claim c = *JobQueue(db_, settings_).claim("w1");
  ResultStore results(db_);
  ProgressReport first;
  for (int step = 0; step <= 10; ++step) first.rows.push_back(row(step));
  ASSERT_TRUE(results.report(c.lease, first, 60.0));
  const std::string copy = scratch_.file("copy.sqlite");
  EXPECT_GT(backup_database(db_, copy), 0);

  ProgressReport more;
  more.rows = {row(11)};
  ASSERT_TRUE(results.report(c.lease, more, 60.0));
  EXPECT_THROW(backup_database(db_, copy), BackupTargetExists);
  EXPECT_THROW(backup_database(db_, scratch_.file("none/copy.sqlite")), std::runtime_error);
  {
    Db copied(copy);
    EXPECT_EQ(ResultStore(copied).history(1), first.rows)
        << "the copy is the database of its time, kept";
    EXPECT_EQ(StudyStore(copied).study(1)->at("runs_total"), 2);
  }
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(scratch_.path())) {
    files.push_back(entry.path().filename().string());
  }
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files,
            (std::vector<std::string>{
                "copy.sqlite", "study.sqlite", "study.sqlite-shm", "study.sqlite-wal"}))
      << "no temporary file is left, and no directory made";
}

TEST_F(Store, CheckpointRegistrationsFollowTheGenerationsOnDisk) {
  submit_tiny();
  JobQueue queue(db_, settings_);
  ResultStore results(db_);
  const Claim c = *queue.claim("w1");
  for (int step : {0, 10, 20}) {
    ProgressReport r;
    r.checkpoint = CheckpointRow{step, 0.5 * step, "/p" + std::to_string(step), "h", 1, 0.0};
    r.checkpoint_steps_on_disk = {step, std::max(0, step - 10)};
    ASSERT_TRUE(results.report(c.lease, r, 60.0));
  }
  std::vector<int> steps;
  for (const CheckpointRow& r : results.checkpoints(1)) steps.push_back(r.step);
  EXPECT_EQ(steps, (std::vector<int>{20, 10}));
}

TEST_F(Store, RunsAndOutcomesAreFilteredByCaseValues) {
  submit_tiny();
  JobQueue queue(db_, settings_);
  ResultStore results(db_);
  StudyStore studies(db_);
  for (int n = 0; n < 2; ++n) {
    const Claim c = *queue.claim("w1");
    OutcomeRow end;
    end.kind = "end";
    end.classification = "settled";
    end.branch = n == 0 ? "symmetric" : "port-burst";
    end.phi_eq_deg = n == 0 ? 0.1 : 10.2;
    end.rule = "test";
    ASSERT_TRUE(results.complete(c.lease, {end}));
  }
  RunFilter low_vis4;
  low_vis4.parameters = {{"numerics.dissipation.vis4", "lt", 2.0}};
  const Page runs = studies.runs(low_vis4, {});
  ASSERT_EQ(runs.items.size(), 1u);
  EXPECT_EQ(runs.items[0].at("id"), 2);
  EXPECT_EQ(runs.items[0].at("branch"), "port-burst");
  OutcomeFilter burst;
  burst.run = low_vis4;
  burst.branch = "port-burst";
  EXPECT_EQ(studies.outcomes(burst, {}).items.size(), 1u);
  burst.branch = "symmetric";
  EXPECT_TRUE(studies.outcomes(burst, {}).items.empty());
  RunFilter scheme;
  scheme.parameters = {{"numerics.scheme", "eq", "jst"}};
  EXPECT_EQ(studies.runs(scheme, {}).items.size(), 2u);
  RunFilter succeeded;
  succeeded.state = "succeeded";
  const Page first = studies.runs(succeeded, {1, 0});
  ASSERT_EQ(first.items.size(), 1u);
  ASSERT_FALSE(first.next_page_token.empty());
  const Page second = studies.runs(succeeded, {1, std::stoll(first.next_page_token)});
  ASSERT_EQ(second.items.size(), 1u);
  EXPECT_EQ(second.items[0].at("id"), 2);
  EXPECT_TRUE(second.next_page_token.empty());
  EXPECT_THROW(check({"numerics.vis4'; DROP TABLE runs; --", "eq", 1}), std::invalid_argument);
  EXPECT_THROW(check({"numerics.scheme", "like", "j%"}), std::invalid_argument);
}

TEST_F(Store, EveryChangeIsAnEventInOrder) {
  const std::int64_t study = submit_tiny();
  JobQueue queue(db_, settings_);
  const Claim c = *queue.claim("w1");
  queue.release(c.lease);
  std::vector<std::string> types;
  std::int64_t last = 0;
  for (const Event& e : events_after(db_, 0, 100)) {
    EXPECT_GT(e.id, last);
    last = e.id;
    types.push_back(e.type);
  }
  EXPECT_EQ(types, (std::vector<std::string>{"study.submitted", "run.started", "run.released"}));
  EXPECT_EQ(events_after(db_, 1, 100, study).size(), 2u);
  EXPECT_EQ(events_after(db_, 0, 100, std::nullopt, 2).size(), 0u);
}

// A point with every breakdown criterion set on one side or the other, and some none.
DatabasePointRow point_with_criteria(int item) {
  flow::DatabasePoint p;
  p.phi_deg = 2.5 * item;
  p.forces.moment = {-0.01 * item, 0.5, 1.0 / 3.0};
  p.cycles = 100 + item;
  p.breakdown_port = {0.5, 0.25 + item / 64.0, std::nullopt, std::sqrt(0.5)};
  p.breakdown_starboard = {std::nullopt, 0.875, 0.375 + item / 64.0, 0.625};
  return point_row(item, p);
}

TEST_F(Store, DatabasePointsKeepEveryBreakdownCriterionThroughTheStoreAndItsJson) {
  submit_tiny();
  JobQueue queue(db_, settings_);
  ResultStore results(db_);
  const Claim c = *queue.claim("w1");
  ProgressReport report;
  report.points = {point_with_criteria(1), point_with_criteria(2)};
  // The worker's upload, as the server parses it.
  ProgressReport uploaded;
  from_json(json::parse(to_json(report).dump()), uploaded);
  ASSERT_EQ(uploaded.points, report.points);
  ASSERT_TRUE(results.report(c.lease, uploaded, 60.0));
  const std::vector<DatabasePointRow> stored = results.database_points(c.lease.run_id);
  EXPECT_EQ(stored, report.points);

  const json j = to_json(stored[1]);
  EXPECT_EQ(j.at("breakdown_port_x"), 0.5);
  EXPECT_EQ(j.at("breakdown_port_deceleration_x"), 0.25 + 2 / 64.0);
  EXPECT_TRUE(j.at("breakdown_port_total_pressure_x").is_null());
  EXPECT_EQ(j.at("breakdown_port_helicity_x"), std::sqrt(0.5));
  EXPECT_TRUE(j.at("breakdown_starboard_x").is_null());
  EXPECT_EQ(j.at("breakdown_starboard_deceleration_x"), 0.875);
  EXPECT_EQ(j.at("breakdown_starboard_total_pressure_x"), 0.375 + 2 / 64.0);
  EXPECT_EQ(j.at("breakdown_starboard_helicity_x"), 0.625);

  // An older worker sends the primary criterion only: the others are none.
  json old = j;
  for (const flow::PointBreakdownField& b : flow::kPointBreakdownFields) {
    if (!flow::is_primary(b)) old.erase(b.name);
  }
  DatabasePointRow parsed;
  from_json(old, parsed, "points[0]");
  EXPECT_EQ(parsed.breakdown_port,
            (flow::BreakdownCriteria{0.5, std::nullopt, std::nullopt, std::nullopt}));
  EXPECT_EQ(parsed.breakdown_starboard, flow::BreakdownCriteria{});
  EXPECT_EQ(parsed.Cl, stored[1].Cl);
  // The primary one is no newer member: without it the point is refused.
  old.erase("breakdown_starboard_x");
  try {
    from_json(old, parsed, "points[0]");
    ADD_FAILURE() << "a point without breakdown_starboard_x was accepted";
  } catch (const JsonFieldError& e) {
    EXPECT_EQ(e.path(), "points[0].breakdown_starboard_x");
  }
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_TRUE(in) << path;
  return text.str();
}

// A study database made before points kept the four criteria, with a database run's point in
// it: the migration keeps the point as it was, the criteria it did not store NULL.
TEST_F(Store, MigratingFromVersionTwoKeepsThePointsWithTheNewCriteriaNull) {
  Db old(scratch_.file("version2.sqlite"));
  for (const char* file : {"0001_init.sql", "0002_databases.sql"}) {
    old.exec(read_text(std::string(ROLLSIM_MIGRATIONS_DIR) + "/" + file));
  }
  old.exec("PRAGMA user_version = 2");
  StudyStore(old).submit(tiny_study(), std::nullopt, 2);
  old.exec(
      "INSERT INTO database_points (run_id, item, sweep, delta_deg, phi_deg, CL_lift, CD, CY, "
      "Cl_roll, Cm, Cn, cycles, residual_drop_orders, converged, breakdown_port_x, "
      "breakdown_starboard_x) VALUES (1, 1, 'up', 0, -5, 0.75, 0.25, 0, 0.0625, 0.5, 0, 120, "
      "5.5, 1, 0.625, NULL), (1, 2, 'up', 0, 5, 0.75, 0.25, 0, -0.0625, 0.5, 0, 130, 5.25, 1, "
      "NULL, 0.875)");
  EXPECT_EQ(migrate(old), 5);
  const std::vector<DatabasePointRow> points = ResultStore(old).database_points(1);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0].Cl, 0.0625);
  EXPECT_EQ(points[0].cycles, 120);
  EXPECT_EQ(points[0].breakdown_port,
            (flow::BreakdownCriteria{0.625, std::nullopt, std::nullopt, std::nullopt}));
  EXPECT_EQ(points[0].breakdown_starboard, flow::BreakdownCriteria{});
  EXPECT_EQ(points[1].phi_deg, 5.0);
  EXPECT_EQ(points[1].breakdown_port, flow::BreakdownCriteria{});
  EXPECT_EQ(points[1].breakdown_starboard,
            (flow::BreakdownCriteria{0.875, std::nullopt, std::nullopt, std::nullopt}));
  // New points keep all four.
  JobQueue queue(old, settings_);
  const Claim c = *queue.claim("w1");
  ProgressReport report;
  report.points = {point_with_criteria(3)};
  ASSERT_TRUE(ResultStore(old).report(c.lease, report, 60.0));
  EXPECT_EQ(ResultStore(old).database_points(c.lease.run_id).back(), report.points[0]);
}

}  // namespace
}  // namespace rollsim::server
