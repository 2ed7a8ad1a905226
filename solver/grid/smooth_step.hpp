// SPDX-License-Identifier: MIT
// Smooth blending functions shared by the generator and the deformation.
#pragma once

#include <algorithm>

namespace rollsim::grid {

// 0 for t <= 0, 1 for t >= 1, cubic with zero slope at both ends.
inline double smooth_step(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// (1 - t^2)^2 for |t| < 1, else 0: 1 with zero slope at t = 0, compact support.
inline double smooth_decay(double t) {
  if (t <= -1.0 || t >= 1.0) return 0.0;
  const double u = 1.0 - t * t;
  return u * u;
}

}  // namespace rollsim::grid
