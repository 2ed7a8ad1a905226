// SPDX-License-Identifier: MIT
// The semi-discrete residual of a level, R(U) = Q(U) - D(U): the net outward flux of every cell,
// each face's flux computed once and each cell's six faces summed in one fixed order
// (flow/residual_sweep.hpp), so the residual is the same for any number of threads and sums,
// over the block, to the net flux through its boundary (conservation).
//
//   Q: the central part, (F(w_L) + F(w_R)) . S / 2 of the neighbouring cell states; on a slip
//      wall the pressure flux (0, p_w S, p_w x_t . S), p_w extrapolated from the two wall cells.
//   D: the scheme's dissipation, with F = Q - D at every face:
//      jst:       the blended 2nd/4th differences of U (flux/jst.hpp);
//      roe-muscl: Q minus Roe's flux of the MUSCL states (flux/roe.hpp, flux/muscl.hpp).
//      Zero on slip walls.
// The pseudo-time stages evaluate both parts in one sweep (time/rk5.cpp); these two are for
// whoever needs one part alone.
#pragma once

#include "flow/flow_level.hpp"

namespace rollsim::flow {

// Cell spectral radii per direction (the larger of the direction's two faces, relative to the
// grid), their Martinelli-scaled form in level.phi, and the local time step
// dt / V = cfl / (lambda_i + lambda_j + lambda_k) in level.dt_over_volume.
void update_time_step(FlowLevel& level, double cfl);

// level.Q = Q(U) from the current W and its ghosts.
void convective_residual(FlowLevel& level);

// out = D(U) from the current U, W and their ghosts, with the radii of update_time_step.
void dissipative_residual(FlowLevel& level, Array3<Cons>& out);

}  // namespace rollsim::flow
