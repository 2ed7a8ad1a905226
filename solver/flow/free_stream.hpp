// SPDX-License-Identifier: MIT
// Non-dimensional free stream: rho = 1, |u| = 1, p = 1 / (gamma M^2), so that q_inf = 1/2, the
// convective time is tau itself and lengths are in root chords. In body axes at roll angle phi
// the velocity is (cos alpha, sin alpha sin phi, sin alpha cos phi) (testcase.md 2).
#pragma once

#include <cmath>
#include <numbers>

#include "core/state.hpp"

namespace rollsim::flow {

inline double radians(double deg) { return deg * std::numbers::pi / 180.0; }

// The free-stream direction in body axes.
inline Vec3 free_stream_direction(double alpha_deg, double phi_deg) {
  const double a = radians(alpha_deg);
  const double f = radians(phi_deg);
  return Vec3(std::cos(a), std::sin(a) * std::sin(f), std::sin(a) * std::cos(f));
}

inline Prim free_stream_state(double mach, double alpha_deg, double phi_deg, const Gas& gas) {
  return Prim(1.0, free_stream_direction(alpha_deg, phi_deg), 1.0 / (gas.gamma * mach * mach));
}

inline constexpr double kDynamicPressure = 0.5;  // rho |u|^2 / 2 of the free stream

}  // namespace rollsim::flow
