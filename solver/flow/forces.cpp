// SPDX-License-Identifier: MIT
#include "flow/forces.hpp"

#include "flow/free_stream.hpp"
#include "grid/grid_motion.hpp"

namespace rollsim::flow {

ForceCoefficients integrate_forces(const grid::Block& b,
                                   const bc::BlockBoundaries& bc,
                                   const Field<Prim>& W,
                                   const Gas& gas,
                                   double p_inf,
                                   double alpha_deg,
                                   double phi_deg,
                                   const ForceReferences& refs,
                                   double grid_roll_deg) {
  const double unroll_cos = std::cos(radians(grid_roll_deg));
  const double unroll_sin = -std::sin(radians(grid_roll_deg));
  // Sums in a fixed order (serial), so the figures do not depend on the thread count.
  Vec3 force[2] = {Vec3::Zero(), Vec3::Zero()};  // port, starboard
  Vec3 moment[2] = {Vec3::Zero(), Vec3::Zero()};
  for (int j = 0; j < b.cj(); ++j) {
    for (int i = 0; i < b.topology.i_trailing_edge; ++i) {
      if (!bc::is_wall_face(b, bc, i, j)) continue;
      const Vec3& S = b.metrics.face_k(i, j, 0);  // points from the body into the flow
      const double p = bc::wall_pressure(b, bc, W, gas, i, j) - p_inf;
      const Vec3 f = grid::roll_about_x(-p * S, unroll_cos, unroll_sin);
      const Vec3 x = grid::roll_about_x(b.k_face_centre(i, j, 0), unroll_cos, unroll_sin);
      const int side = x.y() < 0.0 ? 0 : 1;
      force[side] += f;
      moment[side] += x.cross(f);
    }
  }
  const double qs = kDynamicPressure * refs.s_ref;
  const double qsl = qs * refs.l_ref;
  // Wind axes: the body rolled by phi about x, the free stream along (cos a, 0, sin a) of the
  // unrolled frame; R_x(phi) takes body components there.
  const double a = radians(alpha_deg);
  const double f = radians(phi_deg);
  const auto to_unrolled = [&](const Vec3& v) {
    return Vec3(v.x(),
                std::cos(f) * v.y() - std::sin(f) * v.z(),
                std::sin(f) * v.y() + std::cos(f) * v.z());
  };
  const Vec3 drag_dir(std::cos(a), 0.0, std::sin(a));
  const Vec3 lift_dir(-std::sin(a), 0.0, std::cos(a));
  ForceCoefficients c;
  const Vec3 total = force[0] + force[1];
  c.body_force = total / qs;
  c.moment = (moment[0] + moment[1]) / qsl;
  const Vec3 wind = to_unrolled(total);
  c.CD = wind.dot(drag_dir) / qs;
  c.CL = wind.dot(lift_dir) / qs;
  c.CY = wind.y() / qs;
  c.port = {to_unrolled(force[0]).dot(lift_dir) / qs, moment[0].x() / qsl};
  c.starboard = {to_unrolled(force[1]).dot(lift_dir) / qs, moment[1].x() / qsl};
  return c;
}

Array3<double> surface_pressure_coefficient(const grid::Block& b,
                                            const bc::BlockBoundaries& bc,
                                            const Field<Prim>& W,
                                            const Gas& gas,
                                            double p_inf) {
  Array3<double> cp(b.ci(), b.cj(), 1, 0.0);
  for (int j = 0; j < b.cj(); ++j) {
    for (int i = 0; i < b.ci(); ++i) {
      const double p = bc::is_wall_face(b, bc, i, j) ? bc::wall_pressure(b, bc, W, gas, i, j)
                                                     : 0.5 * (W(i, j, 0).p() + W(i, j, -1).p());
      cp(i, j, 0) = (p - p_inf) / kDynamicPressure;
    }
  }
  return cp;
}

}  // namespace rollsim::flow
