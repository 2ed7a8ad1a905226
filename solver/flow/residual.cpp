// SPDX-License-Identifier: MIT
#include "flow/residual.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>
#include <vector>

namespace rollsim::flow {
namespace {

// Direction D of the block: cells t = 0 .. n - 1 along lines numbered by (a, b), the other two
// indices in (i, j, k) order; face t lies between cells t - 1 and t.
template <int D>
struct Axis {
  static int n(const grid::Block& g) { return D == 0 ? g.ci() : D == 1 ? g.cj() : g.ck(); }
  static int na(const grid::Block& g) { return D == 0 ? g.cj() : g.ci(); }
  static int nb(const grid::Block& g) { return D == 2 ? g.cj() : g.ck(); }
  static std::array<int, 3> cell(int t, int a, int b) {
    if constexpr (D == 0) return {t, a, b};
    if constexpr (D == 1) return {a, t, b};
    return {a, b, t};
  }
  static const Vec3& face(const grid::Metrics& m, int t, int a, int b) {
    if constexpr (D == 0) return m.face_i(t, a, b);
    if constexpr (D == 1) return m.face_j(a, t, b);
    return m.face_k(a, b, t);
  }
  static double speed(const grid::Block& g, int t, int a, int b) {
    if constexpr (D == 0) return g.speed_i(t, a, b);
    if constexpr (D == 1) return g.speed_j(a, t, b);
    return g.speed_k(a, b, t);
  }
  static bool periodic(const bc::BlockBoundaries& bc) {
    return D == 1 && bc.j == bc::Side::kPeriodic;
  }
};

template <class T, int D>
const T& at(const Field<T>& f, int t, int a, int b) {
  const auto c = Axis<D>::cell(t, a, b);
  return f(c[0], c[1], c[2]);
}
template <class T, int D>
T& at(Array3<T>& f, int t, int a, int b) {
  const auto c = Axis<D>::cell(t, a, b);
  return f(c[0], c[1], c[2]);
}
template <class T, int D>
const T& at(const Array3<T>& f, int t, int a, int b) {
  const auto c = Axis<D>::cell(t, a, b);
  return f(c[0], c[1], c[2]);
}

// Whether face t of line (a, b) is a slip wall: the k = 0 body faces outside the wake cut.
template <int D>
bool is_wall(const FlowLevel& L, int t, int a, int b) {
  return D == 2 && t == 0 && bc::is_wall_face(L.block, L.bc, a, b);
}

// Visits the faces of every line of direction D: face(t, a, b, left_real, right_real) where the
// flags say whether cells t - 1 and t are cells of the block (false: a ghost) and, in a
// periodic direction, face 0 stands for face n too (its left cell is n - 1). Lines are
// independent, so they run in parallel; each line runs its faces in order.
template <int D, class FaceFn>
void for_each_face(const FlowLevel& L, FaceFn&& face) {
  const int n = Axis<D>::n(L.block);
  const int na = Axis<D>::na(L.block);
  const int nb = Axis<D>::nb(L.block);
  const bool periodic = Axis<D>::periodic(L.bc);
#pragma omp parallel for
  for (int b = 0; b < nb; ++b) {
    for (int a = 0; a < na; ++a) {
      for (int t = 0; t < n + (periodic ? 0 : 1); ++t) face(t, a, b, periodic || t > 0, t < n);
    }
  }
}

// Adds face flux F to its two cells: outward for the left cell, inward for the right one.
template <int D>
void scatter(
    Array3<Cons>& out, int n, int t, int a, int b, bool left_real, bool right_real, const Cons& F) {
  if (left_real) at<Cons, D>(out, t > 0 ? t - 1 : n - 1, a, b) += F;
  if (right_real) at<Cons, D>(out, t, a, b) -= F;
}

template <int D>
void convective_direction(FlowLevel& L) {
  const int n = Axis<D>::n(L.block);
  for_each_face<D>(L, [&](int t, int a, int b, bool lr, bool rr) {
    const Vec3& S = Axis<D>::face(L.block.metrics, t, a, b);
    if (S.isZero(0.0)) return;  // a collapsed face carries no flux
    const double g = Axis<D>::speed(L.block, t, a, b);
    Cons F;
    if (is_wall<D>(L, t, a, b)) {
      const double p = bc::wall_pressure(at<Prim, D>(L.W, 0, a, b), at<Prim, D>(L.W, 1, a, b));
      F = Cons(0.0, p * S, p * g);
    } else {
      F = flux::jst_central_flux(
          at<Prim, D>(L.W, t - 1, a, b), at<Prim, D>(L.W, t, a, b), S, g, L.gas);
    }
    scatter<D>(L.Q, n, t, a, b, lr, rr, F);
  });
}

// The Martinelli-scaled radius of the cell on the far side of face t in direction D for a
// ghost cell: the cell itself where the ghost is a copy of a block cell (the O closure, the wake
// cut), otherwise the interior neighbour.
template <int D>
double ghost_phi(const FlowLevel& L, int t, int a, int b, int n) {
  if (D == 2 && t == 0 && L.bc.k_min == bc::Side::kBody && L.block.topology.is_cut_face(a, b)) {
    return L.phi(a, L.block.topology.cut_partner_cell_j(b), 0)[2];
  }
  return at<Vec3, D>(L.phi, t == 0 ? 0 : n - 1, a, b)[D];
}

template <int D>
void jst_direction(FlowLevel& L, const flux::Jst& s, Array3<Cons>& out) {
  const int n = Axis<D>::n(L.block);
  const auto sensor = [&](int t, int a, int b) {
    if (!s.pressure_sensor) return 1.0;
    return flux::jst_pressure_sensor(at<Prim, D>(L.W, t - 1, a, b).p(),
                                     at<Prim, D>(L.W, t, a, b).p(),
                                     at<Prim, D>(L.W, t + 1, a, b).p());
  };
  for_each_face<D>(L, [&](int t, int a, int b, bool lr, bool rr) {
    const Vec3& S = Axis<D>::face(L.block.metrics, t, a, b);
    if (S.isZero(0.0) || is_wall<D>(L, t, a, b)) return;
    const double phi_l =
        lr ? at<Vec3, D>(L.phi, t > 0 ? t - 1 : n - 1, a, b)[D] : ghost_phi<D>(L, t, a, b, n);
    const double phi_r = rr ? at<Vec3, D>(L.phi, t, a, b)[D] : ghost_phi<D>(L, t, a, b, n);
    const double lambda = 0.5 * (phi_l + phi_r);
    const double nu = flux::jst_face_sensor(sensor(t - 1, a, b), sensor(t, a, b));
    const Cons d = flux::jst_dissipation(s.coeffs,
                                         lambda,
                                         nu,
                                         at<Cons, D>(L.U, t - 2, a, b),
                                         at<Cons, D>(L.U, t - 1, a, b),
                                         at<Cons, D>(L.U, t, a, b),
                                         at<Cons, D>(L.U, t + 1, a, b));
    scatter<D>(out, n, t, a, b, lr, rr, d);
  });
}

template <int D>
void upwind_direction(FlowLevel& L, const flux::Upwind& s, Array3<Cons>& out) {
  const int n = Axis<D>::n(L.block);
  for_each_face<D>(L, [&](int t, int a, int b, bool lr, bool rr) {
    const Vec3& S = Axis<D>::face(L.block.metrics, t, a, b);
    if (S.isZero(0.0) || is_wall<D>(L, t, a, b)) return;
    const double g = Axis<D>::speed(L.block, t, a, b);
    const Prim& w_l = at<Prim, D>(L.W, t - 1, a, b);
    const Prim& w_r = at<Prim, D>(L.W, t, a, b);
    const Cons central = flux::jst_central_flux(w_l, w_r, S, g, L.gas);
    Cons roe;
    if (s.first_order) {
      roe = flux::roe_flux(w_l, w_r, S, g, L.gas, s.roe);
    } else {
      const auto [face_l, face_r] = flux::muscl_face_states(
          at<Prim, D>(L.W, t - 2, a, b), w_l, w_r, at<Prim, D>(L.W, t + 1, a, b), s.muscl);
      roe = flux::roe_flux(face_l, face_r, S, g, L.gas, s.roe);
    }
    scatter<D>(out, n, t, a, b, lr, rr, central - roe);
  });
}

void zero(Array3<Cons>& a) {
  const std::size_t n = a.size();
  Cons* p = a.data();
#pragma omp parallel for
  for (std::size_t c = 0; c < n; ++c) p[c] = Cons();
}

// The spectral radius of a cell in one direction: the larger of its two faces', so that a cell
// beside a collapsed face (the apex line) is not credited with half its open face.
double cell_radius(
    const Prim& w, const Vec3& s0, const Vec3& s1, double g0, double g1, const Gas& gas) {
  return std::max(spectral_radius(w, s0, g0, gas), spectral_radius(w, s1, g1, gas));
}

}  // namespace

void update_time_step(FlowLevel& L, double cfl) {
  const grid::Block& g = L.block;
  const grid::Metrics& m = g.metrics;
  const bool scaled = std::holds_alternative<flux::Jst>(L.scheme);
#pragma omp parallel for
  for (int k = 0; k < g.ck(); ++k) {
    for (int j = 0; j < g.cj(); ++j) {
      for (int i = 0; i < g.ci(); ++i) {
        const Prim& w = L.W(i, j, k);
        const double li = cell_radius(w,
                                      m.face_i(i, j, k),
                                      m.face_i(i + 1, j, k),
                                      g.speed_i(i, j, k),
                                      g.speed_i(i + 1, j, k),
                                      L.gas);
        const double lj = cell_radius(w,
                                      m.face_j(i, j, k),
                                      m.face_j(i, j + 1, k),
                                      g.speed_j(i, j, k),
                                      g.speed_j(i, j + 1, k),
                                      L.gas);
        const double lk = cell_radius(w,
                                      m.face_k(i, j, k),
                                      m.face_k(i, j, k + 1),
                                      g.speed_k(i, j, k),
                                      g.speed_k(i, j, k + 1),
                                      L.gas);
        L.dt_over_volume(i, j, k) = cfl / (li + lj + lk);
        if (scaled) {
          L.phi(i, j, k) = flux::martinelli_scaled_radii(Vec3(li, lj, lk));
        } else {
          L.phi(i, j, k) = Vec3(li, lj, lk);
        }
      }
    }
  }
}

void convective_residual(FlowLevel& L) {
  zero(L.Q);
  convective_direction<0>(L);
  convective_direction<1>(L);
  convective_direction<2>(L);
}

void dissipative_residual(FlowLevel& L, Array3<Cons>& out) {
  zero(out);
  add_dissipative_residual(L, out);
}

void add_dissipative_residual(FlowLevel& L, Array3<Cons>& out) {
  std::visit(
      [&](const auto& s) {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, flux::Jst>) {
          jst_direction<0>(L, s, out);
          jst_direction<1>(L, s, out);
          jst_direction<2>(L, s, out);
        } else {
          upwind_direction<0>(L, s, out);
          upwind_direction<1>(L, s, out);
          upwind_direction<2>(L, s, out);
        }
      },
      L.scheme);
}

}  // namespace rollsim::flow
