// SPDX-License-Identifier: MIT
#include "grid/quality.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace rollsim::grid {
namespace {

constexpr double kDegenerateRatio = 1e-12;

Vec3 i_face_centre(const Array3<Vec3>& x, int i, int j, int k) {
  return 0.25 * (x(i, j, k) + x(i, j + 1, k) + x(i, j, k + 1) + x(i, j + 1, k + 1));
}
Vec3 j_face_centre(const Array3<Vec3>& x, int i, int j, int k) {
  return 0.25 * (x(i, j, k) + x(i + 1, j, k) + x(i, j, k + 1) + x(i + 1, j, k + 1));
}
Vec3 k_face_centre(const Array3<Vec3>& x, int i, int j, int k) {
  return 0.25 * (x(i, j, k) + x(i + 1, j, k) + x(i, j + 1, k) + x(i + 1, j + 1, k));
}

struct CellShape {
  double skewness;
  double aspect_ratio;
};

CellShape cell_shape(const Array3<Vec3>& x, int i, int j, int k) {
  const Vec3 ei = i_face_centre(x, i + 1, j, k) - i_face_centre(x, i, j, k);
  const Vec3 ej = j_face_centre(x, i, j + 1, k) - j_face_centre(x, i, j, k);
  const Vec3 ek = k_face_centre(x, i, j, k + 1) - k_face_centre(x, i, j, k);
  const double li = ei.norm();
  const double lj = ej.norm();
  const double lk = ek.norm();
  const double cos_ij = std::abs(ei.dot(ej)) / (li * lj);
  const double cos_jk = std::abs(ej.dot(ek)) / (lj * lk);
  const double cos_ki = std::abs(ek.dot(ei)) / (lk * li);
  return {std::max({cos_ij, cos_jk, cos_ki}), std::max({li, lj, lk}) / std::min({li, lj, lk})};
}

// Smallest distance between the point sets a and b. Points of a are visited in order of a lower
// bound (their distance to b's bounding box) and the scan stops once the bound exceeds the best
// distance found, which skips most of the far field.
double min_distance(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  Vec3 lo = b.front();
  Vec3 hi = b.front();
  for (const Vec3& p : b) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  std::vector<std::pair<double, std::size_t>> order(a.size());
  for (std::size_t n = 0; n < a.size(); ++n) {
    const Vec3 outside = (lo - a[n]).cwiseMax(a[n] - hi).cwiseMax(Vec3::Zero());
    order[n] = {outside.squaredNorm(), n};
  }
  std::sort(order.begin(), order.end());
  double best = std::numeric_limits<double>::infinity();
  for (const auto& [bound, n] : order) {
    if (bound >= best) break;
    for (const Vec3& p : b) best = std::min(best, (a[n] - p).squaredNorm());
  }
  return std::sqrt(best);
}

}  // namespace

GridQuality assess_quality(const Array3<Vec3>& x, const Metrics& m, const CoGridTopology& t) {
  const int ni = x.ni();
  const int nj = x.nj();
  const int nk = x.nk();
  GridQuality q;
  q.cells = static_cast<long>(ni - 1) * (nj - 1) * (nk - 1);
  q.wall_spacing_min = std::numeric_limits<double>::infinity();

  // Volumes are summed per k plane then in order, so the figure does not depend on threads.
  std::vector<double> plane_sum(nk - 1, 0.0);
  double volume_min = std::numeric_limits<double>::infinity();
  double volume_max = -std::numeric_limits<double>::infinity();
  long nonpositive = 0;
  double skewness_max = 0.0;
  double aspect_max = 0.0;
  long degenerate = 0;
  double closure_max = 0.0;
#pragma omp parallel for reduction(min : volume_min) reduction(max : volume_max, skewness_max,   \
                                                                   aspect_max, closure_max)      \
    reduction(+ : nonpositive, degenerate)
  for (int k = 0; k < nk - 1; ++k) {
    for (int j = 0; j < nj - 1; ++j) {
      for (int i = 0; i < ni - 1; ++i) {
        const double v = m.volume(i, j, k);
        plane_sum[k] += v;
        volume_min = std::min(volume_min, v);
        volume_max = std::max(volume_max, v);
        if (!(v > 0.0)) ++nonpositive;
        const CellShape shape = cell_shape(x, i, j, k);
        skewness_max = std::max(skewness_max, shape.skewness);
        aspect_max = std::max(aspect_max, shape.aspect_ratio);
        const double faces[6] = {m.face_i(i, j, k).norm(),
                                 m.face_i(i + 1, j, k).norm(),
                                 m.face_j(i, j, k).norm(),
                                 m.face_j(i, j + 1, k).norm(),
                                 m.face_k(i, j, k).norm(),
                                 m.face_k(i, j, k + 1).norm()};
        double largest = 0.0;
        double total = 0.0;
        for (double a : faces) {
          largest = std::max(largest, a);
          total += a;
        }
        // Each face is counted once: at the cell on its high-index side, and boundary faces
        // on the high end at the last cell.
        const double tiny = kDegenerateRatio * largest;
        degenerate += (faces[0] < tiny) + (faces[2] < tiny) + (faces[4] < tiny);
        if (i == ni - 2) degenerate += faces[1] < tiny;
        if (j == nj - 2) degenerate += faces[3] < tiny;
        if (k == nk - 2) degenerate += faces[5] < tiny;
        closure_max = std::max(closure_max, closure_vector(m, i, j, k).norm() / total);
      }
    }
  }
  q.volume_min = volume_min;
  q.volume_max = volume_max;
  q.nonpositive_volumes = nonpositive;
  q.skewness_max = skewness_max;
  q.aspect_ratio_max = aspect_max;
  q.degenerate_faces = degenerate;
  q.closure_error_max = closure_max;
  for (double s : plane_sum) q.volume_sum += s;

  std::vector<Vec3> body;
  double spacing_min = q.wall_spacing_min;
  double spacing_max = 0.0;
  for (int j = 0; j < nj; ++j) {
    for (int i = 0; i < ni; ++i) {
      if (!t.is_wall_node(i, j)) continue;
      body.push_back(x(i, j, 0));
      const double h = (x(i, j, 1) - x(i, j, 0)).norm();
      spacing_min = std::min(spacing_min, h);
      spacing_max = std::max(spacing_max, h);
    }
  }
  q.wall_spacing_min = spacing_min;
  q.wall_spacing_max = spacing_max;

  // Far field: the outer level. Outflow: the last station, measured from the wing only, since
  // the sting itself runs through the outflow boundary.
  std::vector<Vec3> far;
  std::vector<Vec3> outflow;
  for (int j = 0; j < nj; ++j) {
    for (int i = 0; i < ni; ++i) far.push_back(x(i, j, nk - 1));
    for (int k = 0; k < nk; ++k) outflow.push_back(x(ni - 1, j, k));
  }
  std::vector<Vec3> wing;
  for (int j = 0; j < nj; ++j) {
    for (int i = 0; i <= t.i_trailing_edge; ++i) wing.push_back(x(i, j, 0));
  }
  q.farfield_distance = min_distance(far, body);
  q.outflow_distance = min_distance(outflow, wing);
  return q;
}

}  // namespace rollsim::grid
