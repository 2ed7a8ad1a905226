// SPDX-License-Identifier: MIT
#include "flow/breakdown.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "flow/vortex_fields.hpp"

namespace rollsim::flow {
namespace {

// The peak of the values through (-1, minus), (0, centre), (1, plus), kept within half a cell of
// the centre: the vertex of the parabola through their logarithms where all are positive (exact
// for a Gaussian profile, which a parabola through the values themselves would pull towards the
// centre cell of a core a few cells wide), else through the values.
double peak_offset(double minus, double centre, double plus) {
  if (minus > 0.0 && centre > 0.0 && plus > 0.0) {
    minus = std::log(minus);
    centre = std::log(centre);
    plus = std::log(plus);
  }
  const double curvature = minus - 2.0 * centre + plus;
  if (!(curvature < 0.0)) return 0.0;
  return std::clamp(0.5 * (minus - plus) / curvature, -0.5, 0.5);
}

// Linear between the centre and the neighbour on the side of offset s: a parabola through a peak
// a few cells wide would overshoot it.
template <class T>
T at_offset(const T& minus, const T& centre, const T& plus, double s) {
  return s >= 0.0 ? T(centre + s * (plus - centre)) : T(centre - s * (minus - centre));
}

// A station's search region: that side's cells over the upper surface, the lower k levels.
struct Region {
  int j_begin;
  int j_end;
  int k_end;

  bool contains(int j, int k) const { return j >= j_begin && j < j_end && k >= 0 && k < k_end; }
};

// The area, normal to x, of the connected cells of station i around (jc, kc) whose loss is at
// least half the centre's, as the radius of a circle.
double core_radius(
    const grid::Block& b, const Array3<double>& loss, const Region& r, int i, int jc, int kc) {
  const double half = 0.5 * loss(i, jc, kc);
  const int nj = r.j_end - r.j_begin;
  std::vector<char> seen(static_cast<std::size_t>(nj) * r.k_end, 0);
  const auto mark = [&](int j, int k) -> char& {
    return seen[static_cast<std::size_t>(k) * nj + (j - r.j_begin)];
  };
  std::vector<std::pair<int, int>> stack{{jc, kc}};
  mark(jc, kc) = 1;
  double area = 0.0;
  while (!stack.empty()) {
    const auto [j, k] = stack.back();
    stack.pop_back();
    area += 0.5 * std::abs(b.metrics.face_i(i, j, k).x() + b.metrics.face_i(i + 1, j, k).x());
    const std::pair<int, int> neighbours[] = {{j - 1, k}, {j + 1, k}, {j, k - 1}, {j, k + 1}};
    for (const auto& [jn, kn] : neighbours) {
      if (!r.contains(jn, kn) || mark(jn, kn) != 0 || loss(i, jn, kn) < half) continue;
      mark(jn, kn) = 1;
      stack.emplace_back(jn, kn);
    }
  }
  return std::sqrt(area / std::numbers::pi);
}

// The first x where `value` falls to `limit` (at or below, `or_equal`; else strictly below)
// after it was above it (`after_above`) or from the first station on; linear between stations.
std::optional<double> first_fall(const std::vector<CoreSample>& core,
                                 double CoreSample::*value,
                                 double limit,
                                 bool or_equal,
                                 bool after_above) {
  const auto fallen = [&](double v) { return or_equal ? v <= limit : v < limit; };
  bool armed = !after_above;
  for (std::size_t n = 0; n < core.size(); ++n) {
    const double v = core[n].*value;
    if (!armed) {
      armed = v > limit;
      continue;
    }
    if (!fallen(v)) continue;
    if (n == 0) return core[0].x;
    const double before = core[n - 1].*value;
    const double t = before > v ? (before - limit) / (before - v) : 1.0;
    return core[n - 1].x + std::clamp(t, 0.0, 1.0) * (core[n].x - core[n - 1].x);
  }
  return std::nullopt;
}

// (c): the first run of station intervals where the loss rises faster than `jump` per chord,
// across which the core's cone angle r / x grows by more than `growth` (an intact conical core
// keeps it); the middle of its steepest interval.
std::optional<double> loss_jump_x(const std::vector<CoreSample>& core, double jump, double growth) {
  std::size_t n = 0;
  while (n + 1 < core.size()) {
    const auto slope = [&](std::size_t m) {
      const double dx = core[m + 1].x - core[m].x;
      return dx > 0.0 ? (core[m + 1].total_pressure_loss - core[m].total_pressure_loss) / dx : 0.0;
    };
    if (slope(n) <= jump) {
      ++n;
      continue;
    }
    std::size_t end = n;  // the run is the intervals n .. end
    std::size_t steepest = n;
    while (end + 2 < core.size() && slope(end + 1) > jump) {
      ++end;
      if (slope(end) > slope(steepest)) steepest = end;
    }
    const CoreSample& first = core[n];
    const CoreSample& last = core[end + 1];
    if (last.radius * first.x > (1.0 + growth) * first.radius * last.x) {
      return 0.5 * (core[steepest].x + core[steepest + 1].x);
    }
    n = end + 1;
  }
  return std::nullopt;
}

SideBreakdown side_breakdown(const grid::Block& b,
                             const Field<Prim>& W,
                             const VortexFields& f,
                             double u_inf,
                             const BreakdownSettings& s,
                             const Region& r) {
  SideBreakdown side;
  std::vector<Vec3> velocity;
  std::vector<Vec3> vorticity;
  for (int i = 0; i < b.topology.i_trailing_edge; ++i) {
    const double x_station = b.cell_centre(i, r.j_begin, 0).x();
    if (x_station < s.x_start) continue;
    int jc = r.j_begin;
    int kc = 0;
    for (int k = 0; k < r.k_end; ++k) {
      for (int j = r.j_begin; j < r.j_end; ++j) {
        if (f.total_pressure_loss(i, j, k) > f.total_pressure_loss(i, jc, kc)) {
          jc = j;
          kc = k;
        }
      }
    }
    const Array3<double>& loss = f.total_pressure_loss;
    if (loss(i, jc, kc) <= s.min_core_loss) continue;
    const bool in_j = r.contains(jc - 1, kc) && r.contains(jc + 1, kc);
    const bool in_k = r.contains(jc, kc - 1) && r.contains(jc, kc + 1);
    const double sj =
        in_j ? peak_offset(loss(i, jc - 1, kc), loss(i, jc, kc), loss(i, jc + 1, kc)) : 0.0;
    const double sk =
        in_k ? peak_offset(loss(i, jc, kc - 1), loss(i, jc, kc), loss(i, jc, kc + 1)) : 0.0;
    // Separably in j and in k from the centre cell.
    const auto interpolate = [&](const auto& value) {
      using T = decltype(value(jc, kc));
      const T c = value(jc, kc);
      T v = c;
      if (in_j) v = T(v + at_offset(value(jc - 1, kc), c, value(jc + 1, kc), sj) - c);
      if (in_k) v = T(v + at_offset(value(jc, kc - 1), c, value(jc, kc + 1), sk) - c);
      return v;
    };
    CoreSample c;
    c.position = interpolate([&](int j, int k) { return b.cell_centre(i, j, k); });
    c.x = c.position.x();
    c.total_pressure_loss = interpolate([&](int j, int k) { return loss(i, j, k); });
    c.radius = core_radius(b, loss, r, i, jc, kc);
    side.core.push_back(c);
    velocity.push_back(interpolate([&](int j, int k) { return W(i, j, k).velocity(); }));
    vorticity.push_back(interpolate([&](int j, int k) { return f.vorticity(i, j, k); }));
  }
  const std::size_t n = side.core.size();
  for (std::size_t m = 0; m < n; ++m) {
    CoreSample& c = side.core[m];
    const Vec3 chord =
        side.core[std::min(m + 1, n - 1)].position - side.core[m == 0 ? 0 : m - 1].position;
    // A core line that turns more than 60 deg from x is not a direction but scatter.
    if (chord.norm() > 0.0 && chord.x() > 0.5 * chord.norm()) c.direction = chord.normalized();
    c.axial_velocity = velocity[m].dot(c.direction) / u_inf;
    const double norms = velocity[m].norm() * vorticity[m].norm();
    c.helicity = norms > 0.0 ? std::abs(velocity[m].dot(vorticity[m])) / norms : 0.0;
  }
  BreakdownCriteria& x = side.criteria;
  x.reversed_flow_x = first_fall(side.core, &CoreSample::axial_velocity, 0.0, true, false);
  x.deceleration_x = first_fall(side.core, &CoreSample::axial_velocity, 1.0, false, true);
  x.total_pressure_x = loss_jump_x(side.core, s.loss_jump, s.cone_growth);
  x.helicity_x = first_fall(side.core, &CoreSample::helicity, s.helicity_limit, false, true);
  return side;
}

}  // namespace

VortexBreakdown detect_breakdown(const grid::Block& b,
                                 const Field<Prim>& W,
                                 const Prim& free_stream,
                                 const Gas& gas,
                                 const BreakdownSettings& s) {
  const VortexFields f = vortex_fields(b, W, free_stream, gas);
  const double u_inf = free_stream.velocity().norm();
  const int q = b.topology.quadrant;
  const int k_end = std::max(1, static_cast<int>(s.core_height * b.ck()));
  // Cells between the port tip (j = q) and the upper symmetry plane (2q), and between that and
  // the starboard tip (3q): the upper surface of each side.
  return {side_breakdown(b, W, f, u_inf, s, {q, 2 * q, k_end}),
          side_breakdown(b, W, f, u_inf, s, {2 * q, 3 * q, k_end})};
}

}  // namespace rollsim::flow
