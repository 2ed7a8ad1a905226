// SPDX-License-Identifier: MIT
// The implicit LU-SGS pseudo-time step (Yoon and Jameson 1988), matrix free: the backward-Euler
// system of the level,
//
//   (V / dt + c_new V / dtau) dU + dR/dU dU = -R*(U),
//
// with R linearised as a first-order flux of spectral-radius dissipation, so that each face
// couples two cells through (A_n dU_n - omega lambda_n dU_n) / 2 and the diagonal is a scalar,
// is solved approximately by one symmetric Gauss-Seidel pass: a forward sweep over the cells in
// increasing index order, using the lower neighbours' new increments, then a backward sweep
// using the upper ones'. A_n dU_n, the neighbour's flux Jacobian applied to its increment
// (euler_flux_differential), lies on the chain of dependencies that orders a sweep cell after
// cell, so it is formed without a division, and the diagonal is applied as its reciprocal,
// computed off that chain: the divisions of a flux difference F(U_n + dU_n) - F(U_n) there made
// the step 40 % dearer. The O closure and the wake cut couple their cells like any inner face;
// across the far field and the wall the ghost's increment is zero (explicit), though the face
// still adds to the diagonal. The apex line's faces are collapsed and carry nothing.
//
// The right-hand side is the full residual of the scheme (JST or Roe-MUSCL, with the multigrid
// forcing and the physical-time terms), so the converged state is the scheme's; the implicit
// operator only changes how fast it is reached. Cell (i, j, k)'s update depends only on those of
// its lower (upper) neighbours, so the threads can share a sweep in slabs of k, pipelined over
// the j planes, and the result is the same for any number of threads. A row of cells along i
// forms what does not wait on its own increments four cells at a time in lanes (the couplings in
// j and k, across the O closure and the wake cut, the i neighbour's part of its coupling and the
// diagonal) and runs only the recurrence along i cell by cell, each cell with the bits of the
// one-cell arithmetic (time/lu_sgs_kernels.hpp).
#pragma once

#include "flow/flow_level.hpp"

namespace rollsim::time {

struct LuSgs {
  double cfl = 1e6;    // pseudo-time CFL number: V / dt = (lambda_i + lambda_j + lambda_k) / cfl
  double omega = 1.0;  // over-relaxation of the implicit dissipation, >= 1 for dominance
};

// One LU-SGS step of the level; returns the RMS density residual (R*_rho / V) before it.
double lu_sgs_step(flow::FlowLevel& level, const LuSgs& settings);

}  // namespace rollsim::time
