// SPDX-License-Identifier: MIT
// Cell fields that show the leading-edge vortices and their breakdown: vorticity, the
// total-pressure loss that the sharp edge feeds into the cores, and the normalized helicity.
// Vorticity is the Green-Gauss curl over each cell's six faces, the face velocity the mean of
// the two cells beside it (ghost cells at the boundaries, so a slip wall sees its tangential
// velocity); on a uniform stream it is zero to round-off on any closed grid.
#pragma once

#include "core/array3.hpp"
#include "core/field.hpp"
#include "core/state.hpp"
#include "core/vec3.hpp"
#include "grid/block.hpp"

namespace rollsim::flow {

struct VortexFields {
  Array3<Vec3> vorticity;              // curl of the velocity, per cell
  Array3<double> total_pressure_loss;  // 1 - p0 / p0_inf
  Array3<double> helicity;             // V . w / (|V| |w|), signed, in [-1, 1]; 0 where |w| = 0
};

// p (1 + (gamma - 1) / 2 M^2)^(gamma / (gamma - 1)).
double total_pressure(const Prim& w, const Gas& gas);

// The fields on the block's cells; W's ghost cells must hold the boundary conditions.
VortexFields vortex_fields(const grid::Block& block,
                           const Field<Prim>& W,
                           const Prim& free_stream,
                           const Gas& gas);

}  // namespace rollsim::flow
