// SPDX-License-Identifier: MIT
// Leading-edge vortex breakdown, per side, from a flow solution. At every station over the wing
// the vortex core is taken as the cell of least total pressure above that side's upper surface
// (in an Euler solution the total-pressure loss made at the sharp edge is rolled up into the
// core). Ahead of breakdown the core is a jet, its axial (body x) velocity above the free
// stream's; breakdown stagnates or reverses it. The breakdown position is the most upstream x
// from which the core's axial velocity stays below `axial_fraction` of the free stream's down
// to the trailing edge, interpolated linearly between stations; none if the core is intact at
// the trailing edge.
#pragma once

#include <optional>
#include <vector>

#include "core/field.hpp"
#include "core/state.hpp"
#include "grid/block.hpp"

namespace rollsim::flow {

struct BreakdownSettings {
  double axial_fraction = 0.1;  // stagnation: core axial velocity below this share of u_inf,x
  double x_start = 0.1;         // stations ahead of this x / c_r are not searched (apex region)
  double core_height = 0.5;     // the core is searched in the lower share of the k levels
};

struct CoreSample {
  double x = 0.0;                // station x / c_r (cell centres)
  Vec3 position = Vec3::Zero();  // the core cell's centre
  double axial_velocity = 0.0;   // u_x / u_inf,x at the core
};

struct SideBreakdown {
  std::optional<double> x;       // x / c_r of breakdown, none over the wing
  std::vector<CoreSample> core;  // per station from x_start to the trailing edge
};

struct VortexBreakdown {
  SideBreakdown port;
  SideBreakdown starboard;
};

VortexBreakdown detect_breakdown(const grid::Block& block,
                                 const Field<Prim>& W,
                                 const Prim& free_stream,
                                 const Gas& gas,
                                 const BreakdownSettings& settings = {});

}  // namespace rollsim::flow
