// SPDX-License-Identifier: MIT
#include "flow/breakdown.hpp"

#include <cmath>
#include <limits>

namespace rollsim::flow {
namespace {

// p0 / p_inf-free measure of total pressure: p (1 + (gamma - 1) / 2 M^2)^(gamma / (gamma - 1)).
double total_pressure(const Prim& w, const Gas& gas) {
  const double m2 = w.velocity().squaredNorm() * w.rho() / (gas.gamma * w.p());
  return w.p() * std::pow(1.0 + 0.5 * (gas.gamma - 1.0) * m2, gas.gamma / (gas.gamma - 1.0));
}

SideBreakdown side_breakdown(const grid::Block& b,
                             const Field<Prim>& W,
                             const Prim& free_stream,
                             const Gas& gas,
                             const BreakdownSettings& s,
                             int j_begin,
                             int j_end) {
  SideBreakdown side;
  const int k_end = std::max(1, static_cast<int>(s.core_height * b.ck()));
  const double u_ref = free_stream.u();
  for (int i = 0; i < b.topology.i_trailing_edge; ++i) {
    const double x = b.cell_centre(i, j_begin, 0).x();
    if (x < s.x_start) continue;
    double least = std::numeric_limits<double>::infinity();
    int jc = j_begin;
    int kc = 0;
    for (int k = 0; k < k_end; ++k) {
      for (int j = j_begin; j < j_end; ++j) {
        const double p0 = total_pressure(W(i, j, k), gas);
        if (p0 < least) {
          least = p0;
          jc = j;
          kc = k;
        }
      }
    }
    side.core.push_back({x, b.cell_centre(i, jc, kc), W(i, jc, kc).u() / u_ref});
  }
  // Walk upstream from the trailing edge while the core stays stagnated.
  const auto burst = [&](const CoreSample& c) { return c.axial_velocity < s.axial_fraction; };
  int first_burst = static_cast<int>(side.core.size());
  while (first_burst > 0 && burst(side.core[first_burst - 1])) --first_burst;
  if (first_burst == static_cast<int>(side.core.size())) return side;
  if (first_burst == 0) {
    side.x = side.core.front().x;
    return side;
  }
  const CoreSample& a = side.core[first_burst - 1];
  const CoreSample& c = side.core[first_burst];
  const double t = (a.axial_velocity - s.axial_fraction) / (a.axial_velocity - c.axial_velocity);
  side.x = a.x + t * (c.x - a.x);
  return side;
}

}  // namespace

VortexBreakdown detect_breakdown(const grid::Block& b,
                                 const Field<Prim>& W,
                                 const Prim& free_stream,
                                 const Gas& gas,
                                 const BreakdownSettings& s) {
  const int q = b.topology.quadrant;
  // Cells between the port tip (j = q) and the upper symmetry plane (2q), and between that and
  // the starboard tip (3q): the upper surface of each side.
  return {side_breakdown(b, W, free_stream, gas, s, q, 2 * q),
          side_breakdown(b, W, free_stream, gas, s, 2 * q, 3 * q)};
}

}  // namespace rollsim::flow
