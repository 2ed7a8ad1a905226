// SPDX-License-Identifier: MIT
#include "flow/residual.hpp"

#include <algorithm>
#include <cmath>

#include "core/parallel.hpp"
#include "flow/residual_sweep.hpp"

namespace rollsim::flow {
namespace {

// The spectral radius of a cell in one direction: the larger of its two faces',
// |u . S - x_t . S| + c |S|, so that a cell beside a collapsed face (the apex line) is not
// credited with half its open face. The cell's sound speed c is passed in, computed once.
double cell_radius(const Vec3& u, double c, const Vec3& s0, const Vec3& s1, double g0, double g1) {
  return std::max(std::abs(u.dot(s0) - g0) + c * s0.norm(),
                  std::abs(u.dot(s1) - g1) + c * s1.norm());
}

}  // namespace

void update_time_step(FlowLevel& L, double cfl) {
  const grid::Block& g = L.block;
  const grid::Metrics& m = g.metrics;
  const bool scaled = !std::holds_alternative<flux::Upwind>(L.scheme);
  const int ni = g.ci();
  // Returns the cell's radii (i, j, k) and sets its time step.
  const auto radii_setting_time_step = [&](int i, int j, int k) {
    const Prim& w = L.W(i, j, k);
    const Vec3 u = w.velocity();
    const double c = sound_speed(w, L.gas);
    const Vec3 lambda(cell_radius(u,
                                  c,
                                  m.face_i(i, j, k),
                                  m.face_i(i + 1, j, k),
                                  g.speed_i(i, j, k),
                                  g.speed_i(i + 1, j, k)),
                      cell_radius(u,
                                  c,
                                  m.face_j(i, j, k),
                                  m.face_j(i, j + 1, k),
                                  g.speed_j(i, j, k),
                                  g.speed_j(i, j + 1, k)),
                      cell_radius(u,
                                  c,
                                  m.face_k(i, j, k),
                                  m.face_k(i, j, k + 1),
                                  g.speed_k(i, j, k),
                                  g.speed_k(i, j, k + 1)));
    L.dt_over_volume(i, j, k) = cfl / (lambda[0] + lambda[1] + lambda[2]);
    return lambda;
  };
#pragma omp parallel for if (worth_threads(m.volume.size()))
  for (int k = 0; k < g.ck(); ++k) {
    for (int j = 0; j < g.cj(); ++j) {
      if (!scaled) {
        for (int i = 0; i < ni; ++i) L.phi(i, j, k) = radii_setting_time_step(i, j, k);
        continue;
      }
      // Two cells at a time share the cube roots' chains of divisions.
      int i = 0;
      for (; i + 1 < ni; i += 2) {
        flux::martinelli_scaled_radii(radii_setting_time_step(i, j, k),
                                      radii_setting_time_step(i + 1, j, k),
                                      L.phi(i, j, k),
                                      L.phi(i + 1, j, k));
      }
      if (i < ni) L.phi(i, j, k) = flux::martinelli_scaled_radii(radii_setting_time_step(i, j, k));
    }
  }
}

void convective_residual(FlowLevel& L) {
  sweep_residual(
      L, {true, false}, [&](int i, int j, int k, const Cons& q, const Cons&) { L.Q(i, j, k) = q; });
}

void dissipative_residual(FlowLevel& L, Array3<Cons>& out) {
  sweep_residual(
      L, {false, true}, [&](int i, int j, int k, const Cons&, const Cons& d) { out(i, j, k) = d; });
}

}  // namespace rollsim::flow
