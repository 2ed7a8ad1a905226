// SPDX-License-Identifier: MIT
// Dual time stepping: each physical step solves, in pseudo time, the backward difference
//
//   (c_new V^{n+1} U^{n+1} + c_now V^n U^n + c_prev V^{n-1} U^{n-1}) / dtau + R(U^{n+1}) = 0,
//
// BDF2 (3/2, -2, 1/2), or BDF1 (1, -1, 0) on the first step, where there is no level n - 1.
// On a moving grid the face speeds x_t . S are not taken from the node velocities but from the
// volumes the faces sweep, with the same backward difference, so that the discrete geometric
// conservation law holds: a uniform flow stays uniform to round-off.
#pragma once

#include "core/array3.hpp"
#include "core/state.hpp"
#include "grid/metrics.hpp"

namespace rollsim::time {

struct BackwardDifference {
  double c_new;
  double c_now;
  double c_prev;  // c_new + c_now + c_prev = 0
};

inline constexpr BackwardDifference kBdf1{1.0, -1.0, 0.0};
inline constexpr BackwardDifference kBdf2{1.5, -2.0, 0.5};

// (c_now V^n U^n + c_prev V^{n-1} U^{n-1}) / dtau; the level n - 1 arrays may be empty for BDF1.
Array3<Cons> physical_source(const BackwardDifference& bdf,
                             double dtau,
                             const Array3<double>& volume_now,
                             const Array3<Cons>& U_now,
                             const Array3<double>& volume_prev,
                             const Array3<Cons>& U_prev);

// x_t . S = (c_new dV^{n+1} - c_prev dV^n) / dtau of every face, from the volumes swept between
// levels n and n + 1 and between n - 1 and n (empty for BDF1). Summed over a cell's faces it is
// (c_new V^{n+1} + c_now V^n + c_prev V^{n-1}) / dtau exactly as the cell volumes change.
grid::FaceScalars gcl_face_speeds(const BackwardDifference& bdf,
                                  double dtau,
                                  const grid::FaceScalars& swept_new,
                                  const grid::FaceScalars& swept_now);

}  // namespace rollsim::time
