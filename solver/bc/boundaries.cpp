// SPDX-License-Identifier: MIT
#include "bc/boundaries.hpp"

#include <array>
#include <cmath>

#include "core/parallel.hpp"

namespace rollsim::bc {
namespace {

constexpr int kGhost = Field<Prim>::kGhost;

void set_ghost(Field<Cons>& U, Field<Prim>& W, int i, int j, int k, const Prim& w, const Gas& gas) {
  W(i, j, k) = w;
  U(i, j, k) = to_cons(w, gas);
}

// The far-field ghosts of a boundary cell: every layer the same state.
void set_far_field_ghosts(Field<Cons>& U,
                          Field<Prim>& W,
                          const std::array<int, 3>& first,
                          const std::array<int, 3>& outward,
                          const Prim& w,
                          const Gas& gas) {
  const Cons u = to_cons(w, gas);
  for (int g = 0; g < kGhost; ++g) {
    const int i = first[0] + g * outward[0];
    const int j = first[1] + g * outward[1];
    const int k = first[2] + g * outward[2];
    W(i, j, k) = w;
    U(i, j, k) = u;
  }
}

void copy_ghost(Field<Cons>& U, Field<Prim>& W, int i, int j, int k, int is, int js, int ks) {
  W(i, j, k) = W(is, js, ks);
  U(i, j, k) = U(is, js, ks);
}

}  // namespace

Prim far_field_state(const Prim& w_in,
                     const Prim& free_stream,
                     const Vec3& area,
                     double grid_normal_speed,
                     const Gas& gas) {
  const double A = area.norm();
  if (A == 0.0) return free_stream;
  const Vec3 n = area / A;
  const double vg = grid_normal_speed / A;
  const double g1 = gas.gamma - 1.0;
  const double c_in = sound_speed(w_in, gas);
  const double c_inf = sound_speed(free_stream, gas);
  const double vn_in = w_in.velocity().dot(n) - vg;
  const double vn_inf = free_stream.velocity().dot(n) - vg;
  if (vn_inf <= -c_inf) return free_stream;  // supersonic inflow
  if (vn_in >= c_in) return w_in;            // supersonic outflow
  const double r_out = vn_in + 2.0 * c_in / g1;
  const double r_in = vn_inf - 2.0 * c_inf / g1;
  const double vn = 0.5 * (r_out + r_in);
  const double c = 0.25 * g1 * (r_out - r_in);
  const bool inflow = vn < 0.0;
  const Prim& ref = inflow ? free_stream : w_in;
  const double vn_ref = inflow ? vn_inf : vn_in;
  const double c_ref = inflow ? c_inf : c_in;
  // The entropy p / rho^gamma of the upwind side kept: rho = rho_ref (c / c_ref)^(2 / (gamma - 1)).
  const double rho = ref.rho() * std::pow(c / c_ref, 2.0 / g1);
  const Vec3 vel = ref.velocity() + (vn - vn_ref) * n;
  return Prim(rho, vel, rho * c * c / gas.gamma);
}

Prim mirrored_state(const Prim& w, const Vec3& area, double grid_normal_speed) {
  const double A2 = area.squaredNorm();
  if (A2 == 0.0) return w;
  const double v_rel = w.velocity().dot(area) - grid_normal_speed;  // (u - x_t) . S
  return Prim(w.rho(), Vec3(w.velocity() - (2.0 * v_rel / A2) * area), w.p());
}

void update_primitives_and_ghosts(const grid::Block& b,
                                  const BlockBoundaries& bc,
                                  const Prim& free_stream,
                                  const Gas& gas,
                                  Field<Cons>& U,
                                  Field<Prim>& W) {
#pragma omp parallel for if (worth_threads(b.metrics.volume.size()))
  for (int k = 0; k < b.ck(); ++k) {
    for (int j = 0; j < b.cj(); ++j) {
      for (int i = 0; i < b.ci(); ++i) W(i, j, k) = to_prim(U(i, j, k), gas);
    }
  }
  update_ghosts(b, bc, free_stream, gas, U, W);
}

void update_ghosts(const grid::Block& b,
                   const BlockBoundaries& bc,
                   const Prim& free_stream,
                   const Gas& gas,
                   Field<Cons>& U,
                   Field<Prim>& W) {
  const int ni = b.ci();
  const int nj = b.cj();
  const int nk = b.ck();
  const auto& m = b.metrics;

  // i sides: the apex line and the outflow.
#pragma omp parallel for if (worth_threads(b.metrics.volume.size()))
  for (int k = 0; k < nk; ++k) {
    for (int j = 0; j < nj; ++j) {
      if (bc.i_min == Side::kApexLine) {
        for (int g = 0; g < kGhost; ++g) copy_ghost(U, W, -1 - g, j, k, g, (j + nj / 2) % nj, k);
      }
      if (bc.i_max == Side::kFarField) {
        const Prim w = far_field_state(
            W(ni - 1, j, k), free_stream, m.face_i(ni, j, k), b.speed_i(ni, j, k), gas);
        set_far_field_ghosts(U, W, {ni, j, k}, {1, 0, 0}, w, gas);
      }
    }
  }

  // j: the O closes on itself.
  if (bc.j == Side::kPeriodic) {
#pragma omp parallel for if (worth_threads(b.metrics.volume.size()))
    for (int k = 0; k < nk; ++k) {
      for (int g = 0; g < kGhost; ++g) {
        for (int i = 0; i < ni; ++i) {
          copy_ghost(U, W, i, -1 - g, k, i, nj - 1 - g, k);
          copy_ghost(U, W, i, nj + g, k, i, g, k);
        }
      }
    }
  }

  // k sides: the body with the wake cut, and the far field.
#pragma omp parallel for if (worth_threads(b.metrics.volume.size()))
  for (int j = 0; j < nj; ++j) {
    for (int i = 0; i < ni; ++i) {
      if (bc.k_min == Side::kBody) {
        const Vec3& wall = m.face_k(i, j, 0);
        for (int g = 0; g < kGhost; ++g) {
          if (b.topology.is_cut_face(i, j)) {
            copy_ghost(U, W, i, j, -1 - g, i, b.topology.cut_partner_cell_j(j), g);
          } else {
            set_ghost(
                U, W, i, j, -1 - g, mirrored_state(W(i, j, g), wall, b.speed_k(i, j, 0)), gas);
          }
        }
      }
      if (bc.k_max == Side::kFarField) {
        const Prim w = far_field_state(
            W(i, j, nk - 1), free_stream, m.face_k(i, j, nk), b.speed_k(i, j, nk), gas);
        set_far_field_ghosts(U, W, {i, j, nk}, {0, 0, 1}, w, gas);
      }
    }
  }
}

}  // namespace rollsim::bc
