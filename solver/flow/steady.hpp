// SPDX-License-Identifier: MIT
// One steady solution of a case at its roll angle and elevon deflection (steady.phi_deg,
// steady.delta_deg): the grid generated and deformed, the free stream in body axes, multigrid
// cycles until the density residual has dropped by steady.residual_drop orders or
// steady.max_cycles were run. No I/O: progress goes through a callback.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "case/case.hpp"
#include "flow/breakdown.hpp"
#include "flow/forces.hpp"
#include "grid/block.hpp"
#include "grid/grid_spec.hpp"
#include "time/multigrid.hpp"

namespace rollsim::flow {

struct CycleRecord {
  int cycle = 0;
  double residual = 0.0;  // RMS density residual of the cycle's first fine stage
  double CL = 0.0;
  double Cl = 0.0;
  double drop_orders = 0.0;  // below the first residual, as SteadyOutcome's
};

struct SteadyOutcome {
  int cycles = 0;
  // log10(first residual / last residual), the first the free stream's with drop_from free-stream
  double residual_drop_orders = 0.0;
  bool converged = false;  // the requested drop was reached
  ForceCoefficients forces;
  std::vector<CycleRecord> history;
};

// The grid settings of the case as the generator's settings.
grid::GridSpec grid_spec_of(const GridSettings& settings);

class SteadySolver {
 public:
  // On the case's grid, generated and deflected by steady.delta_deg.
  explicit SteadySolver(const CaseSpec& spec);
  // On these nodes (already deflected as they should be) of a grid with this topology.
  SteadySolver(const CaseSpec& spec, const grid::CoGridTopology& topology, Array3<Vec3> nodes);

  // Starts from this state (the interior cells of the finest level) instead of the free stream;
  // with steady.drop_from free-stream the free stream's residual is taken first, to measure the
  // drop from.
  void set_state(const Array3<Cons>& U);
  Array3<Cons> state() const;

  // Runs cycles; progress(record) is called after every cycle.
  SteadyOutcome solve(const std::function<void(const CycleRecord&)>& progress = {});

  // One multigrid cycle, and one RK5 step of the finest level alone (benchmarks); each returns
  // the residual of its first stage.
  double cycle_once() { return multigrid_->cycle(); }
  double fine_step_once() { return multigrid_->fine_step(); }

  ForceCoefficients forces() const;
  VortexBreakdown breakdown() const;
  const FlowLevel& finest() const { return multigrid_->finest(); }
  const CaseSpec& spec() const { return spec_; }
  int levels() const { return multigrid_->levels(); }

 private:
  void build(const grid::CoGridTopology& topology, Array3<Vec3> nodes);

  CaseSpec spec_;
  std::unique_ptr<time::Multigrid> multigrid_;
  std::optional<double> free_stream_residual_;  // taken before a restart's state replaced it
};

}  // namespace rollsim::flow
