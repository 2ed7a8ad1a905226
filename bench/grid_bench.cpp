// SPDX-License-Identifier: MIT
// Timings of the grid pipeline on the study's grid (72 x 129 x 33): generation, deformation and
// its rate, metrics and quality.
#include <benchmark/benchmark.h>

#include "grid/c_o_grid.hpp"
#include "grid/deformation.hpp"
#include "grid/grid_spec.hpp"
#include "grid/metrics.hpp"
#include "grid/quality.hpp"

namespace rollsim::grid {
namespace {

const CoGrid& paper_grid() {
  static const CoGrid grid = generate_c_o_grid(grid_preset("paper"));
  return grid;
}

void set_size_counters(benchmark::State& state, const Array3<Vec3>& nodes) {
  const double n = static_cast<double>(nodes.size());
  state.counters["nodes"] = n;
  state.counters["cells"] =
      static_cast<double>(nodes.ni() - 1) * (nodes.nj() - 1) * (nodes.nk() - 1);
  state.counters["nodes_per_s"] =
      benchmark::Counter(n, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_GeneratePaperGrid(benchmark::State& state) {
  const GridSpec spec = grid_preset("paper");
  for (auto _ : state) {
    CoGrid g = generate_c_o_grid(spec);
    benchmark::DoNotOptimize(g.nodes.data());
    benchmark::ClobberMemory();
  }
  set_size_counters(state, paper_grid().nodes);
}
BENCHMARK(BM_GeneratePaperGrid)->Unit(benchmark::kMillisecond);

void BM_DeformPaperGrid(benchmark::State& state) {
  const CoGrid& g = paper_grid();
  const ElevonDeformation deformation(g, ElevonSpec{});
  Array3<Vec3> out;
  for (auto _ : state) {
    deformation.deform(8.0, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  set_size_counters(state, g.nodes);
  state.counters["moving_nodes"] = static_cast<double>(deformation.moving_nodes());
}
BENCHMARK(BM_DeformPaperGrid)->Unit(benchmark::kMillisecond);

void BM_DeformationRatePaperGrid(benchmark::State& state) {
  const CoGrid& g = paper_grid();
  const ElevonDeformation deformation(g, ElevonSpec{});
  Array3<Vec3> out;
  for (auto _ : state) {
    deformation.displacement_rate(8.0, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  set_size_counters(state, g.nodes);
  state.counters["moving_nodes"] = static_cast<double>(deformation.moving_nodes());
}
BENCHMARK(BM_DeformationRatePaperGrid)->Unit(benchmark::kMillisecond);

void BM_MetricsPaperGrid(benchmark::State& state) {
  const CoGrid& g = paper_grid();
  for (auto _ : state) {
    Metrics m = compute_metrics(g.nodes);
    benchmark::DoNotOptimize(m.volume.data());
    benchmark::ClobberMemory();
  }
  set_size_counters(state, g.nodes);
}
BENCHMARK(BM_MetricsPaperGrid)->Unit(benchmark::kMillisecond);

void BM_QualityPaperGrid(benchmark::State& state) {
  const CoGrid& g = paper_grid();
  const Metrics m = compute_metrics(g.nodes);
  for (auto _ : state) {
    GridQuality q = assess_quality(g.nodes, m, g.topology);
    benchmark::DoNotOptimize(q);
  }
  set_size_counters(state, g.nodes);
}
BENCHMARK(BM_QualityPaperGrid)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rollsim::grid

BENCHMARK_MAIN();
