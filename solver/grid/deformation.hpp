// SPDX-License-Identifier: MIT
// Asymmetric elevon deflection as a deformation of the C-O grid (geometry.md, testcase.md 1).
//
// The mean surface of each elevon rotates about the hinge line x = hinge_x: starboard by
// +delta (trailing edge down), port by -delta, with the rotation angle blended smoothly to zero
// across a short spanwise transition outboard of the wing-sting junction (the sting, a rigid
// part of the body, covers the elevons' inboard end up to |y|/b = 0.1375). Every node at the
// same planform position moves alike, so the section's thickness is carried along and the
// surface stays continuous at the hinge; behind the trailing edge the wake cut follows the
// trailing edge and relaxes back, and off the body the displacement decays with the level
// distance. Both coincident sides of the wake cut move identically, so the cut stays closed.
#pragma once

#include <cstddef>
#include <vector>

#include "core/array3.hpp"
#include "core/vec3.hpp"
#include "grid/c_o_grid.hpp"

namespace rollsim::grid {

struct ElevonSpec {
  double hinge_x = 0.9;            // hinge line, x / c_r
  double transition_start = 0.14;  // inboard end of the spanwise blend, |y| / b
  double transition_width = 0.1;   // width of the blend to full deflection, in |y| / b
  double volume_decay = 0.3;       // level distance over which the displacement vanishes [c_r]
  double wake_decay = 0.15;        // distance behind the trailing edge to relax the cut [c_r]

  bool operator==(const ElevonSpec&) const = default;
};

// Throws std::invalid_argument naming the field and the problem.
void validate(const ElevonSpec& spec);

class ElevonDeformation {
 public:
  ElevonDeformation(const CoGrid& undeformed, const ElevonSpec& spec);

  // Node positions for deflection delta (degrees); `out` is resized as needed.
  void deform(double delta_deg, Array3<Vec3>& out) const;

  // d(node position) / d(delta) per degree at deflection delta, for grid velocities.
  void displacement_rate(double delta_deg, Array3<Vec3>& out) const;

  const ElevonSpec& spec() const { return spec_; }
  std::size_t moving_nodes() const { return moving_.size(); }

 private:
  // A node that moves: x' = x + m (cos theta - 1), z' = z - m sin theta, theta = delta c.
  struct MovingNode {
    std::size_t index;
    double arm;            // hinge arm times the decay factors [c_r]
    double angle_per_deg;  // spanwise blend times the side's sign, radians per degree
  };

  ElevonSpec spec_;
  Array3<Vec3> undeformed_;
  std::vector<MovingNode> moving_;
};

}  // namespace rollsim::grid
