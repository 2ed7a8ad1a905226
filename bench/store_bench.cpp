// SPDX-License-Identifier: MIT
// The study database's costs, on a real SQLite file with synchronous=FULL: submitting a
// 100-run study (expansion through the case parser and one transaction), claiming a run from a
// queue of up to 1000 (expired leases checked first), a worker's report of 20 history rows with a
// checkpoint registration (one fenced transaction), and a page of 50 runs filtered by a case value.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "store/db.hpp"
#include "store/job_queue.hpp"
#include "store/result_store.hpp"
#include "store/study_expander.hpp"
#include "store/study_store.hpp"

namespace rollsim::server {
namespace {

Study study_of(int runs) {
  nlohmann::json points = nlohmann::json::array();
  for (int n = 0; n < runs; ++n) points.push_back({1.0 + n * 0.01});
  return expand_study({{"name", "bench"},
                       {"case", {{"grid", {{"preset", "tiny"}}}}},
                       {"method",
                        {{"type", "list"},
                         {"variables", {{{"path", "numerics.dissipation.vis4"}}}},
                         {"list_of_points", points}}}});
}

// A fresh database file in the temporary directory, removed afterwards.
struct ScratchDb {
  ScratchDb()
      : path((std::filesystem::temp_directory_path() / "rollsim_store_bench.sqlite").string()) {
    remove();
    db = std::make_unique<Db>(path);
    migrate(*db);
  }
  ~ScratchDb() {
    db.reset();
    remove();
  }
  void remove() {
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path + suffix);
  }
  std::string path;
  std::unique_ptr<Db> db;
};

void BM_Submit100RunStudy(benchmark::State& state) {
  ScratchDb s;
  StudyStore store(*s.db);
  for (auto _ : state) {
    const Study study = study_of(100);
    benchmark::DoNotOptimize(store.submit(study, std::nullopt, 3));
  }
}
BENCHMARK(BM_Submit100RunStudy)->Unit(benchmark::kMillisecond);

void BM_ClaimFrom1000(benchmark::State& state) {
  ScratchDb s;
  StudyStore store(*s.db);
  const Study study = study_of(1000);
  JobQueue queue(*s.db, {60.0, 3});
  ResultStore results(*s.db);
  for (auto _ : state) {
    state.PauseTiming();
    if (state.iterations() % 1000 == 0) store.submit(study, std::nullopt, 3);
    state.ResumeTiming();
    const std::optional<Claim> claim = queue.claim("bench");
    state.PauseTiming();
    // Finished, as a worker would: the running runs stay as few as the workers.
    results.complete(claim->lease, {});
    state.ResumeTiming();
  }
}
BENCHMARK(BM_ClaimFrom1000)->Unit(benchmark::kMicrosecond)->Iterations(2000);

void BM_Report20RowsAndCheckpoint(benchmark::State& state) {
  ScratchDb s;
  StudyStore(*s.db).submit(study_of(1), std::nullopt, 3);
  JobQueue queue(*s.db, {60.0, 3});
  ResultStore results(*s.db);
  const Lease lease = queue.claim("bench")->lease;
  int step = 0;
  for (auto _ : state) {
    ProgressReport report;
    for (int n = 0; n < 20; ++n) {
      flow::StepRecord r;
      r.step = step++;
      r.tau = 0.5 * r.step;
      report.rows.push_back(r);
    }
    report.checkpoint = CheckpointRow{step - 1, 0.5 * (step - 1), "/c", "h", 1, 0.0};
    report.checkpoint_steps_on_disk = {step - 1};
    benchmark::DoNotOptimize(results.report(lease, report, 60.0));
  }
}
BENCHMARK(BM_Report20RowsAndCheckpoint)->Unit(benchmark::kMillisecond);

void BM_FilteredRunsPage(benchmark::State& state) {
  ScratchDb s;
  StudyStore store(*s.db);
  for (int n = 0; n < 10; ++n) store.submit(study_of(100), std::nullopt, 3);
  RunFilter filter;
  filter.parameters = {{"numerics.dissipation.vis4", "lt", 1.5}};
  for (auto _ : state) benchmark::DoNotOptimize(store.runs(filter, {50, 0}));
}
BENCHMARK(BM_FilteredRunsPage)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rollsim::server

BENCHMARK_MAIN();
