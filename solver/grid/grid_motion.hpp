// SPDX-License-Identifier: MIT
// The moving grid of a free-to-roll run: the body grid with its elevons deflected by delta
// (grid/deformation.hpp), then rolled rigidly by phi about the x axis. The flow is solved in
// the wind frame, where the free stream stays (cos alpha, 0, sin alpha); rolling the grid by
// phi is the same as the free stream of testcase.md 2 in body axes.
#pragma once

#include <cmath>

#include "core/array3.hpp"
#include "core/vec3.hpp"
#include "grid/block.hpp"
#include "grid/c_o_grid.hpp"
#include "grid/deformation.hpp"

namespace rollsim::grid {

class GridMotion {
 public:
  GridMotion(const CoGrid& body, const ElevonSpec& elevon);

  // The node positions at roll angle phi [rad] and deflection delta [deg]; `out` is resized as
  // needed. The same pose always gives bitwise the same nodes.
  void place(double phi, double delta_deg, Array3<Vec3>& out) const;
  // The nodes at deflection delta [deg] before any roll (phi = 0).
  void deflect(double delta_deg, Array3<Vec3>& out) const { deformation_.deform(delta_deg, out); }

 private:
  ElevonDeformation deformation_;
};

// v rolled about x by the angle whose cosine and sine are c and s.
inline Vec3 roll_about_x(const Vec3& v, double c, double s) {
  return Vec3(v.x(), c * v.y() - s * v.z(), s * v.y() + c * v.z());
}

// v rolled by phi [rad] about x: the body's components in the wind frame.
inline Vec3 roll_about_x(const Vec3& v, double phi) {
  return roll_about_x(v, std::cos(phi), std::sin(phi));
}

// `out` becomes `at_rest` rolled by phi [rad] about x: its nodes and face vectors rotated, its
// volumes copied (a rotation keeps them), its face speeds left as they were. The nodes are
// bitwise those of GridMotion::place for the same pose; the face vectors equal those computed
// from the rolled nodes to round-off, at a fraction of the cost.
void roll_block(const Block& at_rest, double phi, Block& out);

}  // namespace rollsim::grid
