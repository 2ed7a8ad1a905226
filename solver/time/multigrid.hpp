// SPDX-License-Identifier: MIT
// Full approximation storage (FAS) multigrid over a hierarchy of C-O levels (Jameson 1983):
// on each level one RK5 step; the state (volume-weighted) and the residual (summed) are
// restricted to the next coarser level, which is driven by the forcing
// P_c = sum R_f - R_c(U_c^0) so that its solution corrects the fine one; the correction
// U_c - U_c^0 comes back by trilinear interpolation in index space. A V cycle visits each
// coarser level once per visit of its parent, a W cycle twice.
#pragma once

#include <array>
#include <vector>

#include "case/case.hpp"
#include "flow/flow_level.hpp"
#include "grid/coarsening.hpp"
#include "time/residual_smoothing.hpp"
#include "time/rk5.hpp"

namespace rollsim::time {

struct MultigridOptions {
  int levels = 3;
  CycleKind cycle = CycleKind::kW;
  int pre_sweeps = 1;   // RK5 steps on a coarse level before it is restricted further
  int post_sweeps = 0;  // RK5 steps on a coarse level after it received its correction
};

class Multigrid {
 public:
  // Builds the coarse levels below `fine` (as many of options.levels as the grid allows) with
  // the numerics' scheme per level.
  Multigrid(flow::FlowLevel fine,
            const NumericsSettings& numerics,
            const MultigridOptions& options,
            const PseudoTime& pseudo_time);

  // One cycle; returns the RMS density residual of the finest level's first RK stage.
  double cycle();
  // One RK5 step of the finest level without the coarse levels (single-grid cost).
  double fine_step();

  flow::FlowLevel& finest() { return levels_.front(); }
  const flow::FlowLevel& finest() const { return levels_.front(); }
  int levels() const { return static_cast<int>(levels_.size()); }
  const flow::FlowLevel& level(int l) const { return levels_[l]; }

  // Re-reads the finest level's geometry (after the grid moved) into every coarse level.
  void update_coarse_geometry();

 private:
  void visit(int l);
  // The coarse-grid correction of level coarse - 1: restrict, visit once (V) or twice (W), and
  // interpolate the correction back.
  void correct_from(int coarse);
  void restrict_to(int coarse);
  void prolong_correction(int coarse);

  MultigridOptions options_;
  PseudoTime pseudo_time_;
  std::vector<flow::FlowLevel> levels_;
  std::vector<grid::Coarsening> plans_;  // plans_[l]: level l to l + 1
  std::vector<std::array<grid::Prolongation1d, 3>> prolongation_;
  std::vector<Array3<Cons>> restricted_;  // U_c^0 of each coarse level
  std::vector<ResidualSmoother> smoothers_;
};

}  // namespace rollsim::time
