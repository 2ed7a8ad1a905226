// SPDX-License-Identifier: MIT
// Full approximation storage (FAS) multigrid over a hierarchy of C-O levels (Jameson 1983):
// on each level one pseudo-time step; the state (volume-weighted) and the residual (summed) are
// restricted to the next coarser level, which is driven by the forcing
// P_c = sum R_f - R_c(U_c^0) so that its solution corrects the fine one; the correction
// U_c - U_c^0 comes back by trilinear interpolation in index space. A V cycle visits each
// coarser level once per visit of its parent, a W cycle twice.
//
// The pseudo-time step is RK5 (time/rk5.hpp), or with numerics.smoother lu-sgs the implicit
// LU-SGS step (time/lu_sgs.hpp) on the finest level and, for roe-muscl, on every level. The
// coarse levels of jst keep RK5: their operator (central flux, a constant 2nd difference on
// Martinelli-scaled radii) is not dominated by LU-SGS's upwind-like implicit operator, and with
// LU-SGS there the W cycle diverged on the `coarse` grid.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "case/case.hpp"
#include "flow/flow_level.hpp"
#include "grid/coarsening.hpp"
#include "time/lu_sgs.hpp"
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

  // One cycle; returns the RMS density residual of the finest level before its step.
  double cycle();
  // One pseudo-time step of the finest level without the coarse levels (single-grid cost).
  double fine_step();
  // The RMS density residual of the finest level's state, as cycle() would return it.
  double fine_residual();

  flow::FlowLevel& finest() { return levels_.front(); }
  const flow::FlowLevel& finest() const { return levels_.front(); }
  int levels() const { return static_cast<int>(levels_.size()); }
  const flow::FlowLevel& level(int l) const { return levels_[l]; }

  // The blocks of every level for this finest block, the coarse ones agglomerated from it as
  // the levels' own were: the grid at rest of roll_levels.
  std::vector<grid::Block> level_blocks(grid::Block fine) const;
  // Every level's geometry becomes its block at rest rolled by phi [rad] about x (a moving
  // grid between two changes of deflection, when only the roll changes).
  void roll_levels(const std::vector<grid::Block>& at_rest, double phi);
  // The finest level's grid speeds x_t . S, and on each coarse face the sum over the fine faces
  // it is made of.
  void set_face_speeds(grid::FaceScalars fine);

  // The physical-time coefficient c_new / dtau of dual time on every level (0: steady). The
  // known levels' source belongs to the finest level only: on a coarse level a constant term
  // cancels against its forcing.
  void set_physical_rate(double rate);

 private:
  void visit(int l);
  // The coarse-grid correction of level coarse - 1: restrict, visit once (V) or twice (W), and
  // interpolate the correction back.
  void correct_from(int coarse);
  void restrict_to(int coarse);
  void prolong_correction(int coarse);

  // One pseudo-time step of level l: LU-SGS where it is chosen and suits the level, else RK5.
  double smooth(int l);
  bool lu_sgs_on(int l) const;

  MultigridOptions options_;
  PseudoTime pseudo_time_;
  std::optional<LuSgs> lu_sgs_;
  bool lu_sgs_coarse_ = false;  // LU-SGS on the coarse levels too
  std::vector<flow::FlowLevel> levels_;
  std::vector<grid::Coarsening> plans_;  // plans_[l]: level l to l + 1
  std::vector<std::array<grid::Prolongation1d, 3>> prolongation_;
  std::vector<Array3<Cons>> restricted_;  // U_c^0 of each coarse level
  std::vector<ResidualSmoother> smoothers_;
};

// The multigrid of the numerics' settings (levels, cycle, sweeps, CFL, the RK coefficients of
// the scheme's family) below this finest level.
std::unique_ptr<Multigrid> make_multigrid(flow::FlowLevel fine, const NumericsSettings& numerics);

}  // namespace rollsim::time
