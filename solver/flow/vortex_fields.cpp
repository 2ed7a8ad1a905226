// SPDX-License-Identifier: MIT
#include "flow/vortex_fields.hpp"

#include <cmath>

#include "core/parallel.hpp"

namespace rollsim::flow {

double total_pressure(const Prim& w, const Gas& gas) {
  const double m2 = w.velocity().squaredNorm() * w.rho() / (gas.gamma * w.p());
  return w.p() * std::pow(1.0 + 0.5 * (gas.gamma - 1.0) * m2, gas.gamma / (gas.gamma - 1.0));
}

VortexFields vortex_fields(const grid::Block& b,
                           const Field<Prim>& W,
                           const Prim& free_stream,
                           const Gas& gas) {
  const int ni = b.ci();
  const int nj = b.cj();
  const int nk = b.ck();
  const grid::Metrics& m = b.metrics;
  const double p0_inf = total_pressure(free_stream, gas);
  VortexFields f{Array3<Vec3>(ni, nj, nk, Vec3::Zero()),
                 Array3<double>(ni, nj, nk, 0.0),
                 Array3<double>(ni, nj, nk, 0.0)};
  const auto face_velocity = [&](int i, int j, int k, int di, int dj, int dk) -> Vec3 {
    return 0.5 * (W(i, j, k).velocity() + W(i + di, j + dj, k + dk).velocity());
  };
#pragma omp parallel for schedule( \
    static) if (worth_threads(static_cast <std::size_t>(ni) * nj * nk))
  for (int k = 0; k < nk; ++k) {
    for (int j = 0; j < nj; ++j) {
      for (int i = 0; i < ni; ++i) {
        // Outward S x u summed over the six faces: the curl's volume integral.
        const Vec3 curl = m.face_i(i + 1, j, k).cross(face_velocity(i, j, k, 1, 0, 0)) -
                          m.face_i(i, j, k).cross(face_velocity(i, j, k, -1, 0, 0)) +
                          m.face_j(i, j + 1, k).cross(face_velocity(i, j, k, 0, 1, 0)) -
                          m.face_j(i, j, k).cross(face_velocity(i, j, k, 0, -1, 0)) +
                          m.face_k(i, j, k + 1).cross(face_velocity(i, j, k, 0, 0, 1)) -
                          m.face_k(i, j, k).cross(face_velocity(i, j, k, 0, 0, -1));
        const Vec3 w = curl / m.volume(i, j, k);
        const Prim& cell = W(i, j, k);
        const double norms = cell.velocity().norm() * w.norm();
        f.vorticity(i, j, k) = w;
        f.total_pressure_loss(i, j, k) = 1.0 - total_pressure(cell, gas) / p0_inf;
        f.helicity(i, j, k) = norms > 0.0 ? cell.velocity().dot(w) / norms : 0.0;
      }
    }
  }
  return f;
}

}  // namespace rollsim::flow
