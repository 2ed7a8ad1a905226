// SPDX-License-Identifier: MIT
// The cost of one physical step of a coupled run: microseconds per cell per step with the inner
// iterations taken to 2 orders of residual drop (the C_l test off), while the elevons ramp and
// the wing rolls (trapezoidal coupling, the grid moved in every inner cycle), the inner cycles a
// step needs, and the shares of grid motion and of forces in the step; and the cost of writing
// one checkpoint. Arguments: grid preset (0 coarse, 1 medium, 2 paper), threads, pseudo-time
// smoother (0 RK5, 1 LU-SGS), inner start (0 from U^n, 1 extrapolated where that is better),
// Anderson depth of the inner cycles (0: none).
//
// The timed steps are those of tau 10 to 25 of the first ramp, where the wing rolls from about
// 2 to 25 deg. The first steps after the steady start are not: the wing has hardly moved, so the
// step's reference residual (that of U^n) is mostly what the start left unconverged, and 2 orders
// below it ask for the start's slowest error to be damped (on `paper` 93 cycles in step 1 and
// still 41 in step 5, against 5 to 22 once the wing rolls).
#include <benchmark/benchmark.h>
#include <omp.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <tuple>
#include <utility>

#include "flow/simulation.hpp"
#include "io/checkpoint.hpp"

namespace rollsim::flow {
namespace {

const char* const kPresets[] = {"coarse", "medium", "paper"};

CaseSpec ramp_case(int preset, int smoother, int start, int anderson) {
  CaseSpec spec;
  spec.grid.preset = kPresets[preset];
  spec.numerics.smoother = smoother == 0 ? SmootherKind::kRk5 : SmootherKind::kLuSgs;
  spec.time.inner_start = start == 0 ? InnerStartKind::kPrevious : InnerStartKind::kExtrapolated;
  spec.time.inner_anderson_depth = anderson;
  // A start converged as far as the flow at tau = 0 matters for the cost of a step.
  spec.steady.residual_drop = 3.0;
  spec.time.inner_residual_drop = 2.0;
  spec.time.inner_cl_change = 0.0;
  spec.time.inner_max_cycles = 100;
  spec.schedule.preset = "custom";
  spec.schedule.segments = {{SegmentKind::kRamp, 0.0, 25.0, 0.0, 5.0, 0.0},
                            {SegmentKind::kHold, 25.0, 1000.0, 5.0, 5.0, 0.0}};
  return spec;
}

constexpr double kTimedFromTau = 10.0;
constexpr int kTimedSteps = 30;  // to tau = 25 at the case's dtau = 0.5

// One run per preset, smoother, inner start, Anderson depth, thread count (so that each times
// the same steps) and first timed tau, started on first use and flown untimed to that tau.
Simulation& simulation(int preset,
                       int smoother,
                       int start,
                       int anderson,
                       int threads,
                       double from_tau = kTimedFromTau) {
  static std::map<std::tuple<int, int, int, int, int, double>, std::unique_ptr<Simulation>> runs;
  auto& run = runs[{preset, smoother, start, anderson, threads, from_tau}];
  if (!run) {
    run = std::make_unique<Simulation>(
        Simulation::start(ramp_case(preset, smoother, start, anderson)));
    while (run->tau() < from_tau) run->physical_step();
  }
  return *run;
}

void BM_PhysicalStep(benchmark::State& state) {
  const int preset = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  omp_set_num_threads(threads);
  Simulation& sim = simulation(preset,
                               static_cast<int>(state.range(2)),
                               static_cast<int>(state.range(3)),
                               static_cast<int>(state.range(4)),
                               threads);
  const StepCosts before = sim.costs();
  for (auto _ : state) benchmark::DoNotOptimize(sim.physical_step());
  const StepCosts& after = sim.costs();
  const double steps = after.steps - before.steps;
  const double step_s = after.step_s - before.step_s;
  const double cells = static_cast<double>(sim.state().U.size());
  state.counters["cells"] = cells;
  state.counters["us_per_cell_step"] = step_s * 1e6 / (steps * cells);
  state.counters["inner_cycles"] = (after.inner_cycles - before.inner_cycles) / steps;
  state.counters["us_per_cell_cycle"] =
      step_s * 1e6 / (static_cast<double>(after.inner_cycles - before.inner_cycles) * cells);
  state.counters["grid_motion_share"] = (after.grid_motion_s - before.grid_motion_s) / step_s;
  state.counters["forces_share"] = (after.forces_s - before.forces_s) / step_s;
}
BENCHMARK(BM_PhysicalStep)
    ->ArgsProduct({{0, 1, 2}, {1, 2}, {0, 1}, {0, 1}, {0, 6, 10}})
    ->ArgNames({"preset", "threads", "smoother", "start", "anderson"})
    ->Iterations(kTimedSteps)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

void BM_CheckpointWrite(benchmark::State& state) {
  const int preset = static_cast<int>(state.range(0));
  // One step is enough for a checkpoint to hold both time levels; the write does not depend on
  // how far the wing has rolled.
  Simulation& sim = simulation(preset, 0, 0, 0, 1, 0.5);
  const std::string dir = std::filesystem::temp_directory_path() / "rollsim_checkpoint_bench";
  io::CheckpointStore store(dir);
  const io::CheckpointMeta meta{"{}", "bench", "bench"};
  for (auto _ : state) store.write(meta, sim.tau(), sim.state());
  std::filesystem::remove_all(dir);
  state.counters["MB"] =
      static_cast<double>(sim.state().U.size()) * 2 * sizeof(Cons) / (1024.0 * 1024.0);
}
BENCHMARK(BM_CheckpointWrite)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace rollsim::flow

BENCHMARK_MAIN();
