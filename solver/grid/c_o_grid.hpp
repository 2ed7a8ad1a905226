// SPDX-License-Identifier: MIT
// The C-O grid about the delta wing with sting (geometry.md), generated algebraically from two
// conformal maps: parabolic coordinates (sigma, tau) in the meridional plane wrap the C around
// the apex, and in each cross-section elliptic coordinates about a flat plate, taken through
// the slender-body wing-body map zeta = sigma + r^2 / sigma, wrap the O around plate and sting.
#pragma once

#include <vector>

#include "core/array3.hpp"
#include "core/vec3.hpp"
#include "grid/grid_spec.hpp"
#include "grid/topology.hpp"

namespace rollsim::grid {

struct CoGrid {
  GridSpec spec;
  CoGridTopology topology;
  std::vector<double> station_x;  // body-surface x of each station i (0 at the apex)
  std::vector<double> level_tau;  // parabolic coordinate tau of each level k (0 at the body)
  Array3<Vec3> nodes;

  // The cross-plane distance scale of node level k at station i, sigma_i tau_k: zero on the
  // body, growing to the far field. The deformation decays with it.
  double level_distance(int i, int k) const;
};

CoGrid generate_c_o_grid(const GridSpec& spec);

// The topology (index conventions) of a grid with these settings.
CoGridTopology c_o_topology(const GridSpec& spec);

}  // namespace rollsim::grid
