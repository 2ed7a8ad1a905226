// SPDX-License-Identifier: MIT
// A manufactured steady Euler problem for order-of-accuracy tests: a smooth subsonic state
// U_e(x) on a smoothly distorted unit cube. The box is defined for node indices outside the
// block too, so that ghost cells get their true (smoothly extended) centres.
#pragma once

#include <cmath>
#include <numbers>

#include "core/state.hpp"
#include "core/vec3.hpp"

namespace rollsim::testing {

// Node (i, j, k) of a cube of n^3 cells: the unit cube skewed by a sinusoidal shear of 5% of
// its side, so that no cell is orthogonal or uniform and no grid line is straight.
inline Vec3 distorted_box_node(int i, int j, int k, int n) {
  constexpr double kAmplitude = 0.05;
  constexpr double two_pi = 2.0 * std::numbers::pi;
  const double a = static_cast<double>(i) / n;
  const double b = static_cast<double>(j) / n;
  const double c = static_cast<double>(k) / n;
  return Vec3(a + kAmplitude * std::sin(two_pi * b) * std::sin(two_pi * c),
              b + kAmplitude * std::sin(two_pi * c) * std::sin(two_pi * a),
              c + kAmplitude * std::sin(two_pi * a) * std::sin(two_pi * b));
}

// Mach about 0.55 along (0.5, 0.2, 0.1), each variable varying by about 10% of its scale with a
// different wave vector, so that every flux component and every direction of the grid matter.
inline Prim manufactured_state(const Vec3& x, const Gas& gas) {
  constexpr double pi = std::numbers::pi;
  const auto wave = [&](double kx, double ky, double kz, double phase) {
    return pi * (kx * x.x() + ky * x.y() + kz * x.z()) + phase;
  };
  const double rho = 1.0 + 0.1 * std::sin(wave(1.1, 0.7, 0.4, 0.2));
  const Vec3 u(0.5 + 0.05 * std::cos(wave(0.6, 1.2, 0.5, 0.4)),
               0.2 + 0.05 * std::sin(wave(0.9, 0.5, 1.3, 0.1)),
               0.1 + 0.05 * std::cos(wave(0.4, 1.0, 0.8, 0.7)));
  const double p = (1.0 + 0.1 * std::cos(wave(0.8, 0.9, 0.6, 0.5))) / gas.gamma;
  return Prim(rho, u, p);
}

}  // namespace rollsim::testing
