// SPDX-License-Identifier: MIT
// Random physical states and vectors shared by the flux-kernel tests.
#pragma once

#include <random>

#include "core/state.hpp"
#include "core/vec3.hpp"

namespace rollsim::testing {

// Density and pressure in [0.2, 5], velocity components in [-2, 2].
inline Prim random_prim(std::mt19937& rng) {
  std::uniform_real_distribution<double> positive(0.2, 5.0);
  std::uniform_real_distribution<double> velocity(-2.0, 2.0);
  const double rho = positive(rng);
  const Vec3 u(velocity(rng), velocity(rng), velocity(rng));
  return Prim(rho, u, positive(rng));
}

// Components in [-3, 3].
inline Vec3 random_vector(std::mt19937& rng) {
  std::uniform_real_distribution<double> d(-3.0, 3.0);
  return Vec3(d(rng), d(rng), d(rng));
}

}  // namespace rollsim::testing
