// SPDX-License-Identifier: MIT
#include "flow/residual.hpp"

#include <array>
#include <cmath>

#include "core/lanes.hpp"
#include "core/parallel.hpp"
#include "flow/residual_sweep.hpp"

namespace rollsim::flow {
namespace {

// The spectral radius of a cell in one direction: the larger of its two faces',
// |u . S - x_t . S| + c |S|, so that a cell beside a collapsed face (the apex line) is not
// credited with half its open face. The cell's sound speed c is passed in, computed once.
Lanes cell_radius(
    const Vec3Lanes& u, Lanes c, const Vec3Lanes& s0, const Vec3Lanes& s1, Lanes g0, Lanes g1) {
  return larger(magnitude(dot(u, s0) - g0) + c * square_root(dot(s0, s0)),
                magnitude(dot(u, s1) - g1) + c * square_root(dot(s1, s1)));
}

}  // namespace

// Four cells of a row at a time (the last group of a row repeats its last cell in the lanes
// past the end, which are not stored): the cube roots of the radii's scaling are chains of
// divisions whose latency the lanes share.
void update_time_step(FlowLevel& L, double cfl) {
  const grid::Block& g = L.block;
  const grid::Metrics& m = g.metrics;
  const bool scaled = !std::holds_alternative<flux::Upwind>(L.scheme);
  const bool moving = !g.face_speed.empty();
  const int ni = g.ci();
#pragma omp parallel for if (worth_threads(m.volume.size()))
  for (int k = 0; k < g.ck(); ++k) {
    for (int j = 0; j < g.cj(); ++j) {
      for (int i = 0; i < ni; i += kLanes) {
        const std::array<int, kLanes> cell = lane_indices(i, ni);
        const auto gather = [&](const auto& value) {
          return Lanes{value(cell[0]), value(cell[1]), value(cell[2]), value(cell[3])};
        };
        // The faces (and their speeds) of the lanes' cells offset by (di, dj, dk).
        const auto faces = [&](const Array3<Vec3>& f, int di, int dj, int dk) {
          Vec3Lanes s;
          for (int d = 0; d < 3; ++d) {
            s.c[d] = gather([&](int n) { return f(n + di, j + dj, k + dk)[d]; });
          }
          return s;
        };
        const auto speeds = [&](const Array3<double>& f, int di, int dj, int dk) {
          return moving ? gather([&](int n) { return f(n + di, j + dj, k + dk); }) : Lanes{};
        };
        Vec3Lanes u;
        for (int d = 0; d < 3; ++d) u.c[d] = gather([&](int n) { return L.W(n, j, k)[1 + d]; });
        const Lanes p = gather([&](int n) { return L.W(n, j, k).p(); });
        const Lanes rho = gather([&](int n) { return L.W(n, j, k).rho(); });
        const Lanes c = square_root(L.gas.gamma * p / rho);  // as sound_speed
        const grid::FaceScalars& v = g.face_speed;
        const Vec3Lanes lambda{{cell_radius(u,
                                            c,
                                            faces(m.face_i, 0, 0, 0),
                                            faces(m.face_i, 1, 0, 0),
                                            speeds(v.i, 0, 0, 0),
                                            speeds(v.i, 1, 0, 0)),
                                cell_radius(u,
                                            c,
                                            faces(m.face_j, 0, 0, 0),
                                            faces(m.face_j, 0, 1, 0),
                                            speeds(v.j, 0, 0, 0),
                                            speeds(v.j, 0, 1, 0)),
                                cell_radius(u,
                                            c,
                                            faces(m.face_k, 0, 0, 0),
                                            faces(m.face_k, 0, 0, 1),
                                            speeds(v.k, 0, 0, 0),
                                            speeds(v.k, 0, 0, 1))}};
        const Lanes dt_over_volume = cfl / ((lambda[0] + lambda[1]) + lambda[2]);
        const Vec3Lanes phi = scaled ? flux::martinelli_scaled_radii(lambda) : lambda;
        for (int l = 0; l < kLanes && i + l < ni; ++l) {
          L.dt_over_volume(i + l, j, k) = dt_over_volume[l];
          L.phi(i + l, j, k) = Vec3(phi[0][l], phi[1][l], phi[2][l]);
        }
      }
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
