// SPDX-License-Identifier: MIT
#include "grid/deformation.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "grid/body.hpp"
#include "grid/smooth_step.hpp"

namespace rollsim::grid {
namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

[[noreturn]] void fail(const std::string& field, const std::string& problem) {
  throw std::invalid_argument("elevon." + field + ": " + problem);
}

// max(t, 0), rounded over |t| < eps (C1): the hinge kink is exact on the body (eps = 0) and
// softens with distance from it.
double soft_hinge_arm(double t, double eps) {
  if (t >= eps) return t;
  if (t <= -eps) return 0.0;
  return (t + eps) * (t + eps) / (4.0 * eps);
}

}  // namespace

void validate(const ElevonSpec& s) {
  if (!(s.hinge_x > 0.5 && s.hinge_x < 1.0)) fail("hinge_x", "is not in (0.5, 1)");
  if (!(s.transition_start >= 0.0 && s.transition_start < 1.0)) {
    fail("transition_start", "is not in [0, 1)");
  }
  if (!(s.transition_width > 0.0 && s.transition_start + s.transition_width <= 1.0)) {
    fail("transition_width", "is not in (0, 1 - transition_start]");
  }
  if (!(s.volume_decay >= 0.05 && s.volume_decay <= 5.0)) {
    fail("volume_decay", "is not in [0.05, 5] root chords");
  }
  if (!(s.wake_decay >= 0.05 && s.wake_decay <= 5.0)) {
    fail("wake_decay", "is not in [0.05, 5] root chords");
  }
}

ElevonDeformation::ElevonDeformation(const CoGrid& g, const ElevonSpec& spec)
    : spec_(spec), undeformed_(g.nodes) {
  validate(spec);
  const Array3<Vec3>& x = g.nodes;
  for (int k = 0; k < x.nk(); ++k) {
    for (int j = 0; j < x.nj(); ++j) {
      for (int i = 0; i < x.ni(); ++i) {
        const Vec3& p = x(i, j, k);
        const double d = g.level_distance(i, k);
        const double volume_factor = smooth_decay(d / spec.volume_decay);
        const double wake_factor =
            p.x() > 1.0 ? smooth_decay((p.x() - 1.0) / spec.wake_decay) : 1.0;
        const double arm = soft_hinge_arm(p.x() - spec.hinge_x, d) * volume_factor * wake_factor;
        const double eta = std::abs(p.y()) / kWingHalfSpan;
        const double blend = smooth_step((eta - spec.transition_start) / spec.transition_width);
        if (arm == 0.0 || blend == 0.0) continue;
        // Starboard (y > 0) trailing edge down for delta > 0: a rotation about +y by +delta.
        const double side = p.y() > 0.0 ? 1.0 : -1.0;
        moving_.push_back({x.index(i, j, k), arm, side * blend * kRadPerDeg});
      }
    }
  }
}

void ElevonDeformation::deform(double delta_deg, Array3<Vec3>& out) const {
  out = undeformed_;
  Vec3* nodes = out.data();
  const long n = static_cast<long>(moving_.size());
#pragma omp parallel for
  for (long m = 0; m < n; ++m) {
    const MovingNode& node = moving_[m];
    const double theta = delta_deg * node.angle_per_deg;
    Vec3& p = nodes[node.index];
    p.x() += node.arm * (std::cos(theta) - 1.0);
    p.z() -= node.arm * std::sin(theta);
  }
}

void ElevonDeformation::displacement_rate(double delta_deg, Array3<Vec3>& out) const {
  out = Array3<Vec3>(undeformed_.ni(), undeformed_.nj(), undeformed_.nk(), Vec3::Zero());
  Vec3* rates = out.data();
  const long n = static_cast<long>(moving_.size());
#pragma omp parallel for
  for (long m = 0; m < n; ++m) {
    const MovingNode& node = moving_[m];
    const double theta = delta_deg * node.angle_per_deg;
    rates[node.index] = Vec3(-node.arm * std::sin(theta) * node.angle_per_deg,
                             0.0,
                             -node.arm * std::cos(theta) * node.angle_per_deg);
  }
}

}  // namespace rollsim::grid
