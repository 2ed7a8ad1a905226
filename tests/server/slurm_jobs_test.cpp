// SPDX-License-Identifier: MIT
// The Slurm executor's reading of sbatch, squeue and scontrol, its count of jobs to submit, and
// the jobs table: which jobs hold a run, which held a cancelled one, the runs each claimed.
#include "store/slurm_jobs.hpp"

#include <gtest/gtest.h>

#include "../solver/scratch_files.hpp"
#include "store/job_queue.hpp"
#include "store/study_expander.hpp"
#include "store/study_store.hpp"

namespace rollsim::server {
namespace {

TEST(SlurmText, SbatchParsablePrintsTheIdAndMaybeTheCluster) {
  EXPECT_EQ(parse_sbatch_job_id("4711\n"), 4711);
  EXPECT_EQ(parse_sbatch_job_id("4711;cluster-a\n"), 4711);
  EXPECT_EQ(parse_sbatch_job_id(""), std::nullopt);
  EXPECT_EQ(parse_sbatch_job_id("sbatch: error: Batch job submission failed"), std::nullopt);
  EXPECT_EQ(parse_sbatch_job_id("12x"), std::nullopt);
}

TEST(SlurmText, SqueueLinesGiveIdStateAndCommentSkippingArrayTasks) {
  const std::vector<SlurmQueueEntry> e = parse_squeue(
      "  12 RUNNING rollsim:/data/study.sqlite\n"
      "13 PENDING (null)\n"
      "14_2 RUNNING rollsim:/data/study.sqlite\n"
      "15 COMPLETED rollsim:/data/my study.sqlite\n"
      "\n"
      "garbage\n");
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0].job_id, 12);
  EXPECT_EQ(e[0].state, "RUNNING");
  EXPECT_EQ(e[0].comment, "rollsim:/data/study.sqlite");
  EXPECT_EQ(e[1].job_id, 13);
  EXPECT_EQ(e[1].comment, "") << "squeue prints no comment as (null)";
  EXPECT_EQ(e[2].comment, "rollsim:/data/my study.sqlite") << "a comment keeps its spaces";
}

TEST(SlurmText, ScontrolShowsTheJobState) {
  EXPECT_EQ(parse_scontrol_state("JobId=12 JobName=rollsim-worker UserId=root(0) "
                                 "JobState=COMPLETED Reason=None Dependency=(null)"),
            "COMPLETED");
  EXPECT_EQ(parse_scontrol_state("slurm_load_jobs error: Invalid job id specified"), std::nullopt);
  EXPECT_EQ(parse_scontrol_state("OldJobState=RUNNING"), std::nullopt) << "only the field itself";
}

TEST(SlurmText, LiveStatesAndThoseThatMayClaim) {
  for (const char* s : {"PENDING", "RUNNING", "CONFIGURING", "REQUEUED", "SUSPENDED"}) {
    EXPECT_TRUE(slurm_state_is_live(s)) << s;
    EXPECT_TRUE(slurm_state_may_claim(s)) << s;
  }
  EXPECT_TRUE(slurm_state_is_live("COMPLETING"));
  EXPECT_FALSE(slurm_state_may_claim("COMPLETING")) << "its worker has exited";
  for (const char* s : {"COMPLETED",
                        "CANCELLED",
                        "FAILED",
                        "TIMEOUT",
                        "NODE_FAIL",
                        "PREEMPTED",
                        "OUT_OF_MEMORY",
                        "GONE"}) {
    EXPECT_FALSE(slurm_state_is_live(s)) << s;
  }
}

TEST(SlurmText, TheJobOfAWorkerFromItsName) {
  EXPECT_EQ(slurm_job_of_worker("node7/job-4711:123"), 4711);
  EXPECT_EQ(slurm_job_of_worker("node7/job-4711"), 4711);
  EXPECT_EQ(slurm_job_of_worker("local-0:123"), std::nullopt);
  EXPECT_EQ(slurm_job_of_worker("node7/job-:1"), std::nullopt);
  EXPECT_EQ(slurm_job_of_worker("a/job-x/job-9:1"), 9) << "the last /job- names it";
}

TEST(SlurmText, OneJobPerQueuedRunThatNoJobCanTakeWithinTheMaximum) {
  EXPECT_EQ(slurm_jobs_to_submit(3, 0, 0, 8), 3);
  EXPECT_EQ(slurm_jobs_to_submit(3, 0, 0, 2), 2) << "the maximum";
  EXPECT_EQ(slurm_jobs_to_submit(3, 3, 3, 8), 0) << "three pending jobs will take them";
  EXPECT_EQ(slurm_jobs_to_submit(3, 1, 3, 8), 2) << "two jobs are busy with runs";
  EXPECT_EQ(slurm_jobs_to_submit(0, 0, 0, 8), 0);
  EXPECT_EQ(slurm_jobs_to_submit(1, 4, 4, 8), 0) << "more idle jobs than runs";
  EXPECT_EQ(slurm_jobs_to_submit(5, 0, 9, 8), 0) << "over the maximum (lowered at a restart)";
}

class SlurmJobs : public ::testing::Test {
 protected:
  SlurmJobs() : db_(scratch_.file("study.sqlite")) {
    migrate(db_);
    StudyStore(db_).submit(
        expand_study({{"name", "tiny"},
                      {"case", {{"grid", {{"preset", "tiny"}}}, {"time", {{"tau_end", 10.0}}}}},
                      {"method",
                       {{"type", "list"},
                        {"variables", {{{"path", "numerics.dissipation.vis4"}}}},
                        {"list_of_points", {{2.0}, {1.75}, {1.5}}}}}}),
        std::nullopt,
        2);
  }

  testing::ScratchDirectory scratch_;
  Db db_;
};

TEST_F(SlurmJobs, TheViewCountsQueuedRunsAndTheJobsThatHoldOrHeldACancelledOne) {
  SlurmJobStore jobs(db_);
  for (const std::int64_t id : {12, 13, 14}) jobs.add(id, "PENDING", 1.0);
  jobs.add(12, "RUNNING", 2.0);  // known already: left as it is
  JobQueue queue(db_, {60.0, 2});
  const std::optional<Claim> first = queue.claim("node1/job-12:100");
  const std::optional<Claim> second = queue.claim("node1/job-13:101");
  ASSERT_TRUE(first && second);
  queue.cancel_run(second->lease.run_id);

  SlurmQueueView v = jobs.view();
  EXPECT_EQ(v.queued_runs, 1);
  ASSERT_EQ(v.live_jobs.size(), 3u);
  EXPECT_EQ(v.live_jobs[0].state, "PENDING");
  EXPECT_EQ(v.busy_jobs, std::vector<std::int64_t>{12});
  EXPECT_EQ(v.cancelled_jobs, std::vector<std::int64_t>{13});

  jobs.mark_term_sent(13, 3.0);
  jobs.set_state(14, "COMPLETED", 4.0);
  v = jobs.view();
  EXPECT_TRUE(v.cancelled_jobs.empty()) << "signalled once";
  EXPECT_EQ(v.live_jobs.size(), 2u) << "an ended job is no longer live";

  const nlohmann::json all = jobs.jobs_json();
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0]["job_id"], 14) << "newest first";
  EXPECT_EQ(all[0]["state"], "COMPLETED");
  EXPECT_EQ(all[0]["ended_at"], 4.0);
  EXPECT_EQ(all[1]["term_sent_at"], 3.0);
  EXPECT_EQ(all[1]["runs"], nlohmann::json::array({second->lease.run_id}));
  EXPECT_EQ(all[2]["runs"], nlohmann::json::array({first->lease.run_id}));
  EXPECT_EQ((*StudyStore(db_).run(first->lease.run_id))["attempt_log"][0]["slurm_job_id"], 12);
}

}  // namespace
}  // namespace rollsim::server
