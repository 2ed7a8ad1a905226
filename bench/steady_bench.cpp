// SPDX-License-Identifier: MIT
// The steady solver's cost on the study's grid (72 x 129 x 33 points, 290,816 cells) from the
// free stream at phi = 0: microseconds per cell per W cycle (3 levels) and per fine-grid
// pseudo-time step, for the three schemes, both smoothers and 1 and 2 threads, and the resident
// memory of the solver per cell. Arguments: scheme (0 jst, 1 roe-muscl, 2 jst-matrix), threads,
// smoother (0 RK5, 1 LU-SGS). And the machine's memory bandwidth, to set the cycle's traffic
// against.
#include <benchmark/benchmark.h>
#include <omp.h>
#include <sys/resource.h>

#include <chrono>
#include <iterator>
#include <memory>
#include <vector>

#include "flow/steady.hpp"
#include "time/rk5.hpp"

namespace rollsim::flow {
namespace {

constexpr double kCells = 290816.0;  // 71 x 128 x 32
constexpr SchemeKind kSchemes[] = {SchemeKind::kJst, SchemeKind::kRoeMuscl, SchemeKind::kJstMatrix};
constexpr const char* kSchemeNames[] = {"jst", "roe-muscl", "jst-matrix"};

CaseSpec paper_case(int scheme, int smoother) {
  CaseSpec spec;
  spec.grid.preset = "paper";
  spec.numerics.scheme = kSchemes[scheme];
  spec.numerics.smoother = smoother == 0 ? SmootherKind::kRk5 : SmootherKind::kLuSgs;
  return spec;
}

double resident_megabytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

// Every benchmark shares one solver per scheme and smoother, built on first use; a few cycles
// first, so the figures are of a developing flow rather than of the uniform start.
SteadySolver& solver(int scheme, int smoother) {
  static std::unique_ptr<SteadySolver> solvers[std::size(kSchemes)][2];
  std::unique_ptr<SteadySolver>& s = solvers[scheme][smoother];
  if (!s) {
    const double before = resident_megabytes();
    CaseSpec spec = paper_case(scheme, smoother);
    spec.steady.max_cycles = 3;
    s = std::make_unique<SteadySolver>(spec);
    s->solve();
    std::printf("solver memory (%s, %s): %.0f MB peak resident growth, %.0f bytes per cell\n",
                kSchemeNames[scheme],
                smoother == 0 ? "rk5" : "lu-sgs",
                resident_megabytes() - before,
                (resident_megabytes() - before) * 1024.0 * 1024.0 / kCells);
  }
  return *s;
}

// Microseconds per cell per iteration, measured around the timed loop (wall clock).
template <class Step>
void time_per_cell(benchmark::State& state, Step&& step) {
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) benchmark::DoNotOptimize(step());
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  state.counters["us_per_cell"] =
      seconds * 1e6 / (static_cast<double>(state.iterations()) * kCells);
}

void BM_PaperWCycle(benchmark::State& state) {
  const int scheme = static_cast<int>(state.range(0));
  omp_set_num_threads(static_cast<int>(state.range(1)));
  SteadySolver& s = solver(scheme, static_cast<int>(state.range(2)));
  time_per_cell(state, [&] { return s.cycle_once(); });
  state.counters["levels"] = s.levels();
}
BENCHMARK(BM_PaperWCycle)
    ->ArgsProduct({{0, 1, 2}, {1, 2}, {0, 1}})
    ->ArgNames({"scheme", "threads", "smoother"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(4)
    ->UseRealTime();

void BM_PaperFineStep(benchmark::State& state) {
  const int scheme = static_cast<int>(state.range(0));
  omp_set_num_threads(static_cast<int>(state.range(1)));
  SteadySolver& s = solver(scheme, static_cast<int>(state.range(2)));
  time_per_cell(state, [&] { return s.fine_step_once(); });
}
BENCHMARK(BM_PaperFineStep)
    ->ArgsProduct({{0, 1, 2}, {1, 2}, {0, 1}})
    ->ArgNames({"scheme", "threads", "smoother"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(4)
    ->UseRealTime();

// The memory bandwidth a kernel of this machine can draw, for comparison with the cycle's
// traffic: the triad a = b + s c over arrays of four times the paper grid's states (46 MB each,
// beyond the last-level cache), in GB/s of the 24 bytes per element the loop names (a store also
// reads its line first, so the bus carries a third more).
void BM_MemoryTriad(benchmark::State& state) {
  omp_set_num_threads(static_cast<int>(state.range(0)));
  const std::size_t n = static_cast<std::size_t>(4 * 5 * kCells);
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) {
#pragma omp parallel for
    for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + 0.5 * c[i];
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  state.counters["GB_per_s"] =
      24.0 * static_cast<double>(n) * static_cast<double>(state.iterations()) / seconds / 1e9;
}
BENCHMARK(BM_MemoryTriad)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(20)
    ->UseRealTime();

}  // namespace
}  // namespace rollsim::flow

BENCHMARK_MAIN();
