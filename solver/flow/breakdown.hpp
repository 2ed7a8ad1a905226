// SPDX-License-Identifier: MIT
// Leading-edge vortex breakdown, per side, from a flow solution, by four criteria.
//
// The core line: at every streamwise station over the wing, the vortex centre is the point of
// least total pressure above that side's upper surface, between cells by a parabola through the
// logarithms of the loss at the least cell and its neighbours in j and in k. Total pressure, not
// vorticity, marks the centre: in an Euler solution the loss made at the sharp edge rolls up into
// the core and peaks on its axis, ahead of breakdown and after, whereas the largest vorticity lies
// in the feeding shear layer near the edge. A station has a core where that loss exceeds
// `min_core_loss`; the core's direction is the chord between its neighbouring stations' centres.
//
// Along the core (x / c_r, interpolated linearly between stations; none if the criterion is not
// met over the wing):
//   (a) reversed_flow_x: the first x where the velocity along the core u_a <= 0. Breakdown is a
//       stagnation point on the axis followed by reversed flow: the primary criterion.
//   (b) deceleration_x: the first x where u_a / |U_inf| < 1 after the core was a jet (> 1).
//   (c) total_pressure_x: the first jump of the core's total-pressure loss 1 - p0 / p0_inf (a rise
//       faster than `loss_jump` per root chord) across which the core radius grows faster than the
//       conical growth of an intact core (r / x up by `cone_growth`): the station interval of the
//       steepest rise in that jump. The radius is that of the circle with the area of the
//       connected cross-section where the loss exceeds half the core's.
//   (d) helicity_x: the first x where the normalized helicity |H_n| = |V.w| / (|V| |w|) falls
//       below `helicity_limit` after it was above.
#pragma once

#include <optional>
#include <vector>

#include "core/field.hpp"
#include "core/state.hpp"
#include "grid/block.hpp"

namespace rollsim::flow {

struct BreakdownSettings {
  double x_start = 0.1;         // stations ahead of this x / c_r are not searched (apex region)
  double core_height = 0.5;     // the core is searched in the lower share of the k levels
  double min_core_loss = 0.01;  // a station has a core where 1 - p0 / p0_inf exceeds this
  double loss_jump = 1.0;       // (c): d(1 - p0 / p0_inf) / d(x / c_r) of a jump
  double cone_growth = 0.2;     // (c): ... across which r / x grows by more than this share
  double helicity_limit = 0.5;  // (d)
};

struct CoreSample {
  double x = 0.0;                    // x / c_r of the core's centre
  Vec3 position = Vec3::Zero();      // the centre, between cells
  Vec3 direction = Vec3::UnitX();    // unit tangent of the core line
  double axial_velocity = 0.0;       // u_a / |U_inf|
  double total_pressure_loss = 0.0;  // 1 - p0 / p0_inf at the centre
  double helicity = 0.0;             // |H_n| at the centre
  double radius = 0.0;               // core radius [c_r]
};

// Where one side's vortex breaks down by each criterion (x / c_r; none: not met over the wing).
struct BreakdownCriteria {
  std::optional<double> reversed_flow_x;   // (a), the primary criterion
  std::optional<double> deceleration_x;    // (b)
  std::optional<double> total_pressure_x;  // (c)
  std::optional<double> helicity_x;        // (d)

  bool operator==(const BreakdownCriteria&) const = default;
};

// The criteria by name, in the order above: the one list that the outputs naming them follow.
struct BreakdownCriterion {
  const char* name;
  std::optional<double> BreakdownCriteria::*x;
};
inline constexpr BreakdownCriterion kBreakdownCriteria[] = {
    {"reversed_flow_x", &BreakdownCriteria::reversed_flow_x},
    {"deceleration_x", &BreakdownCriteria::deceleration_x},
    {"total_pressure_x", &BreakdownCriteria::total_pressure_x},
    {"helicity_x", &BreakdownCriteria::helicity_x}};

struct SideBreakdown {
  BreakdownCriteria criteria;
  std::vector<CoreSample> core;  // the stations with a core, upstream to downstream
};

struct VortexBreakdown {
  SideBreakdown port;
  SideBreakdown starboard;
};

// W's ghost cells must hold the boundary conditions (the vorticity reads them).
VortexBreakdown detect_breakdown(const grid::Block& block,
                                 const Field<Prim>& W,
                                 const Prim& free_stream,
                                 const Gas& gas,
                                 const BreakdownSettings& settings = {});

}  // namespace rollsim::flow
