// SPDX-License-Identifier: MIT
// LU-SGS's coupling of a cell to a neighbour through a face (lu_sgs.hpp), (A dU - omega lambda
// dU) / 2 with A dU as euler_flux_differential forms it and lambda as spectral_radius, written
// once for one cell (T = double) and for four cells in lanes (T = Lanes): each lane performs the
// one-cell operations in their order, so it gets their bits. It is split where the sweep's chain
// of dependent increments starts: Coupling holds what comes from the neighbour's state and the
// face alone, formed for a whole row in lanes, and apply takes the increment.
#pragma once

#include <cmath>

#include "core/lanes.hpp"
#include "core/state.hpp"

namespace rollsim::time::lu_sgs_detail {

using rollsim::magnitude;
using rollsim::square_root;
inline double magnitude(double x) { return std::abs(x); }
inline double square_root(double x) { return std::sqrt(x); }

// The neighbour's part of the coupling through face S moving with g = x_t . S.
template <class T>
struct Coupling {
  T S[3];
  T vel[3];    // the neighbour's velocity u
  T V;         // u . S
  T V_rel;     // u . S - g
  T half_q2;   // |u|^2 / 2
  T enthalpy;  // (rho E + p) / rho
  T radius;    // omega lambda = omega (|u . S - g| + c |S|)
};

// The dot products in the order of Eigen's Vec3::dot.
template <class T>
[[gnu::always_inline]] inline T dot3(const T* a, const T* b) {
  return (a[0] * b[0] + a[1] * b[1]) + a[2] * b[2];
}

// From the neighbour's rho E and primitive state w (rho, u, v, w, p).
template <class T>
[[gnu::always_inline]] inline Coupling<T> coupling_of(
    T rho_E, const T* w, const T* S, T g, double omega, double gamma) {
  Coupling<T> c;
  for (int d = 0; d < 3; ++d) {
    c.S[d] = S[d];
    c.vel[d] = w[1 + d];
  }
  const T rho = w[0];
  const T p = w[4];
  c.V = dot3(c.vel, S);
  c.V_rel = c.V - g;
  c.half_q2 = 0.5 * dot3(c.vel, c.vel);
  c.enthalpy = (rho_E + p) / rho;
  c.radius = omega * (magnitude(c.V_rel) + square_root(gamma * p / rho) * square_root(dot3(S, S)));
  return c;
}

// The coupling of the neighbour's increment du, out[v] = (A du - omega lambda du)[v] / 2, on an
// open face (the caller gives zero across a collapsed one).
template <class T>
[[gnu::always_inline]] inline void apply(const Coupling<T>& c, const T* du, double gamma, T* out) {
  const T* dm = du + 1;
  const T rho_dV = dot3(dm, c.S) - c.V * du[0];
  const T dp = (gamma - 1.0) * ((du[4] - dot3(c.vel, dm)) + c.half_q2 * du[0]);
  out[0] = 0.5 * ((rho_dV + c.V_rel * du[0]) - c.radius * du[0]);
  for (int d = 0; d < 3; ++d) {
    out[1 + d] = 0.5 * (((c.V_rel * dm[d] + rho_dV * c.vel[d]) + dp * c.S[d]) - c.radius * dm[d]);
  }
  out[4] = 0.5 * (((c.V_rel * du[4] + c.enthalpy * rho_dV) + c.V * dp) - c.radius * du[4]);
}

// The lanes whose face is open, S != 0 (as !S.isZero(0.0)).
inline LaneMask open_faces(const Vec3Lanes& S) {
  return (S[0] != 0.0) | (S[1] != 0.0) | (S[2] != 0.0);
}

// The whole coupling of four neighbours (U's rho E from u, w, du) through four faces; zero
// across a collapsed face.
inline Vec5Lanes coupling(const Vec5Lanes& u,
                          const Vec5Lanes& w,
                          const Vec5Lanes& du,
                          const Vec3Lanes& S,
                          Lanes g,
                          double omega,
                          double gamma) {
  const Coupling<Lanes> c = coupling_of(u[4], w.c, S.c, g, omega, gamma);
  Vec5Lanes out;
  apply(c, du.c, gamma, out.c);
  const LaneMask open = open_faces(S);
  for (int v = 0; v < 5; ++v) out.c[v] = open ? out.c[v] : Lanes{};
  return out;
}

}  // namespace rollsim::time::lu_sgs_detail
