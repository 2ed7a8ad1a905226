// SPDX-License-Identifier: MIT
#include "grid/grid_motion.hpp"

#include "core/parallel.hpp"

namespace rollsim::grid {

GridMotion::GridMotion(const CoGrid& body, const ElevonSpec& elevon) : deformation_(body, elevon) {}

void GridMotion::place(double phi, double delta_deg, Array3<Vec3>& out) const {
  deformation_.deform(delta_deg, out);
  const std::size_t n = out.size();
  Vec3* x = out.data();
  const double c = std::cos(phi);  // once, not per node: libm calls are not hoisted
  const double s = std::sin(phi);
#pragma omp parallel for if (worth_threads(n))
  for (std::size_t p = 0; p < n; ++p) x[p] = roll_about_x(x[p], c, s);
}

}  // namespace rollsim::grid
