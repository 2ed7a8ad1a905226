// SPDX-License-Identifier: MIT
#include "grid/grid_motion.hpp"

#include "core/parallel.hpp"

namespace rollsim::grid {

GridMotion::GridMotion(const CoGrid& body, const ElevonSpec& elevon) : deformation_(body, elevon) {}

namespace {

// `out` (resized as needed) is `from` rolled about x by the angle of cosine c and sine s.
void roll_all(const Array3<Vec3>& from, double c, double s, Array3<Vec3>& out) {
  if (out.ni() != from.ni() || out.nj() != from.nj() || out.nk() != from.nk()) {
    out = Array3<Vec3>(from.ni(), from.nj(), from.nk(), Vec3::Zero());
  }
  const std::size_t n = from.size();
  const Vec3* x = from.data();
  Vec3* y = out.data();
#pragma omp parallel for if (worth_threads(n))
  for (std::size_t p = 0; p < n; ++p) y[p] = roll_about_x(x[p], c, s);
}

}  // namespace

void GridMotion::place(double phi, double delta_deg, Array3<Vec3>& out) const {
  Array3<Vec3> at_rest;
  deformation_.deform(delta_deg, at_rest);
  // The cosine and sine once, not per node: libm calls are not hoisted.
  roll_all(at_rest, std::cos(phi), std::sin(phi), out);
}

void roll_block(const Block& at_rest, double phi, Block& out) {
  const double c = std::cos(phi);
  const double s = std::sin(phi);
  out.topology = at_rest.topology;
  roll_all(at_rest.nodes, c, s, out.nodes);
  roll_all(at_rest.metrics.face_i, c, s, out.metrics.face_i);
  roll_all(at_rest.metrics.face_j, c, s, out.metrics.face_j);
  roll_all(at_rest.metrics.face_k, c, s, out.metrics.face_k);
  out.metrics.volume = at_rest.metrics.volume;
}

}  // namespace rollsim::grid
