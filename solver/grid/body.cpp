// SPDX-License-Identifier: MIT
#include "grid/body.hpp"

#include <algorithm>
#include <cmath>

namespace rollsim::grid {
namespace {

// h(xi) = x1 (a sqrt(xi) + b xi + c xi^2 + d xi^3), the form shared by the leading-edge and
// trailing-edge regions and the sting fairing.
struct Polynomial {
  double x1, a, b, c, d;
  double operator()(double xi) const {
    return x1 * (a * std::sqrt(xi) + xi * (b + xi * (c + xi * d)));
  }
};

constexpr double kLeD = 0.1133386669;
constexpr Polynomial kLeadingEdge{0.15, 0.0, 3 * kLeD, -3 * kLeD, kLeD};
constexpr double kTeD = 0.17000800036901;
constexpr Polynomial kTrailingEdge{0.1, 0.0, 3 * kTeD, -3 * kTeD, kTeD};
constexpr Polynomial kStingFairing{0.36917, 0.100402, 0.332798, -0.395550, 0.136033};

constexpr double kFairingEnd = 0.97974;
constexpr double kStingRadius1 = 0.064119;  // constant part, 0.97974 <= x <= 1.175
constexpr double kStingX2 = 1.175;
constexpr double kStingX3 = 1.253;
constexpr double kStingRadius3 = 0.06564;
constexpr double kStingX4 = 1.684;
constexpr double kStingRadius4 = 0.08258;

double lerp(double x, double x0, double r0, double x1, double r1) {
  return r0 + (r1 - r0) * (x - x0) / (x1 - x0);
}

}  // namespace

double wing_half_span(double x) {
  if (x < 0.0 || x > 1.0) return 0.0;
  return x * kTan25;
}

double wing_half_thickness(double x, double y) {
  const double s = wing_half_span(x);
  const double ay = std::abs(y);
  if (x < 0.0 || x > 1.0 || ay > s) return 0.0;
  double h = kPlateHalfThickness;
  // Streamwise distance from the leading edge, (s - |y|) / tan(25 deg): exactly 0 on the edge.
  const double xi_le = (s - ay) / (kTan25 * kLeadingEdge.x1);
  if (xi_le < 1.0) h = std::min(h, kLeadingEdge(std::max(xi_le, 0.0)));
  const double xi_te = (1.0 - x) / kTrailingEdge.x1;
  if (xi_te < 1.0) h = std::min(h, kTrailingEdge(std::max(xi_te, 0.0)));
  return h;
}

double sting_radius(double x) {
  if (x <= kStingFairingStart) return 0.0;
  if (x < kFairingEnd) return kStingFairing((x - kStingFairingStart) / kStingFairing.x1);
  if (x <= kStingX2) return kStingRadius1;
  if (x <= kStingX3) return lerp(x, kStingX2, kStingRadius1, kStingX3, kStingRadius3);
  if (x <= kStingX4) return lerp(x, kStingX3, kStingRadius3, kStingX4, kStingRadius4);
  return kStingRadius4;
}

double body_half_height(double x, double y) {
  const double r = sting_radius(x);
  const double ay = std::abs(y);
  const double sting = ay < r ? std::sqrt(r * r - ay * ay) : 0.0;
  return std::max(wing_half_thickness(x, y), sting);
}

}  // namespace rollsim::grid
