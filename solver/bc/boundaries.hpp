// SPDX-License-Identifier: MIT
// Boundary conditions as ghost cells. Each of the block's six sides has one kind; filling the
// ghosts from the interior before every residual evaluation lets the flux loops treat every
// face alike (geometry.md: a face of zero area carries no flux, so the apex line needs no
// special flux either).
//
//   apex line (i min): the cells around the singular line continue across it into the cells
//                      diametrically opposite (j + nj_cells / 2);
//   O closure (j):     periodic;
//   body (k min):      slip wall (velocity mirrored about the moving wall; the wall face's flux
//                      is the pressure p_w of wall_pressure), and across the wake cut the
//                      partner cells (topology.hpp);
//   far field (k max and i max, the outflow): characteristic state from the Riemann invariants
//                      of the interior and the free stream, inflow or outflow per face;
//   fixed:             ghosts set by the caller and left alone (verification problems).
#pragma once

#include "core/field.hpp"
#include "core/state.hpp"
#include "grid/block.hpp"

namespace rollsim::bc {

enum class Side { kFixed, kApexLine, kPeriodic, kBody, kFarField };

// How the slip wall's pressure follows from the cells next to it (wall_pressure).
enum class WallPressure {
  kExtrapolated,    // the central scheme's: the pressure extrapolated to the wall
  kCharacteristic,  // the upwind scheme's: that plus the wall's acoustic response
};

struct BlockBoundaries {
  Side i_min = Side::kApexLine;
  Side i_max = Side::kFarField;
  Side j = Side::kPeriodic;  // both ends of j: periodic, or fixed
  Side k_min = Side::kBody;
  Side k_max = Side::kFarField;
  WallPressure wall = WallPressure::kExtrapolated;
};

// The C-O block about the wing (the defaults above), and a block with all ghosts fixed.
inline BlockBoundaries c_o_boundaries() { return {}; }
inline BlockBoundaries fixed_boundaries() {
  return {Side::kFixed, Side::kFixed, Side::kFixed, Side::kFixed, Side::kFixed};
}

// Whether the k = 0 face of cell column (i, j) is a slip wall (rather than the wake cut or an
// open face).
inline bool is_wall_face(const grid::Block& b, const BlockBoundaries& bc, int i, int j) {
  return bc.k_min == Side::kBody && !b.topology.is_cut_face(i, j);
}

// The slip-wall pressure of the k = 0 face of cell column (i, j), from the cells k = 0 and 1:
// p_w = (3 p_0 - p_1) / 2. The characteristic rule adds rho_0 c_0 V_w, V_w the velocity
// extrapolated the same way to the wall, relative to the moving wall and towards it: the pressure
// of the Riemann problem between the flow and its mirror image, which is what an upwind flux at
// the wall face would give. Without it the upwind scheme has no dissipation at the wall face, and
// on the wing its residual stalls in a limit cycle in the wall cells beside the sharp leading
// edge. V_w vanishes at second order in the cell height for a converged smooth flow. Where p_w
// would not be positive it is p_0.
inline double wall_pressure(const grid::Block& b,
                            const BlockBoundaries& bc,
                            const Field<Prim>& W,
                            const Gas& gas,
                            int i,
                            int j) {
  const Prim& w0 = W(i, j, 0);
  double p = 1.5 * w0.p() - 0.5 * W(i, j, 1).p();
  if (bc.wall == WallPressure::kCharacteristic) {
    const Vec3& S = b.metrics.face_k(i, j, 0);  // points from the wall into the flow
    const Vec3 u_wall = 1.5 * w0.velocity() - 0.5 * W(i, j, 1).velocity();
    const double towards_wall = (b.speed_k(i, j, 0) - u_wall.dot(S)) / S.norm();
    p += w0.rho() * sound_speed(w0, gas) * towards_wall;
  }
  return p > 0.0 ? p : w0.p();
}

// The far-field boundary state seen through outward face vector S (moving with grid_normal_speed
// = x_t . S) from interior state w_in: the outgoing Riemann invariant from the interior, the
// incoming one from the free stream; entropy and tangential velocity from the free stream at
// inflow, from the interior at outflow. Supersonic normal flow takes all from the upwind side.
Prim far_field_state(const Prim& w_in,
                     const Prim& free_stream,
                     const Vec3& area,
                     double grid_normal_speed,
                     const Gas& gas);

// The slip-wall ghost of state w: density and pressure kept, the velocity relative to the wall
// mirrored in the wall (area S, grid_normal_speed x_t . S), so the mean normal velocity is the
// wall's.
Prim mirrored_state(const Prim& w, const Vec3& area, double grid_normal_speed);

// From the interior of U: the interior of W, then the ghost cells of W and U on every side that
// is not fixed.
void update_primitives_and_ghosts(const grid::Block& block,
                                  const BlockBoundaries& bc,
                                  const Prim& free_stream,
                                  const Gas& gas,
                                  Field<Cons>& U,
                                  Field<Prim>& W);

// The ghost cells alone, where the interior of W is already that of U.
void update_ghosts(const grid::Block& block,
                   const BlockBoundaries& bc,
                   const Prim& free_stream,
                   const Gas& gas,
                   Field<Cons>& U,
                   Field<Prim>& W);

}  // namespace rollsim::bc
