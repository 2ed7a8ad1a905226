// SPDX-License-Identifier: MIT
// Roe's approximate Riemann solver for one face (testcase.md 5: the accepted substitute for
// Osher's scheme), in the face-normal frame, for a face moving with the grid:
//
//   F = (F(W_L) + F(W_R)) / 2 - |S| / 2 sum_k |lambda_k| alpha_k r_k
//
// with Roe averages (weights sqrt(rho)), the eigenvalues of the relative normal velocity
// V_rel = u~ . n - x_t . n (lambda = V_rel - c~, V_rel, V_rel + c~) and the eigenvectors of the
// fixed-frame Jacobian (grid motion only shifts the eigenvalues). Harten's entropy fix smooths
// |lambda| near zero for the two acoustic waves only, so contacts and shear layers stay exact.
//
// Properties checked in tests/solver/roe_test.cpp: consistency F(W, W) = F(W); exact stationary
// contacts and shear layers on any face; pure upwinding when |V_rel| > c on both sides (as long
// as the acoustic eigenvalues exceed Harten's delta: normal Mach above (1 + e) / (1 - e) for
// entropy_fix e, 1.22 for the default); rotational invariance; F(L, R, S, g) = -F(R, L, -S, -g);
// zero flux through a collapsed (zero-area) face.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/lanes.hpp"
#include "core/state.hpp"
#include "core/vec3.hpp"

namespace rollsim::flux {

struct RoeCoeffs {
  double entropy_fix = 0.1;  // Harten's delta as a fraction of the spectral radius (|u_n| + c)

  bool operator==(const RoeCoeffs&) const = default;
};

// Throws std::invalid_argument naming the field and the problem.
inline void validate(const RoeCoeffs& c) {
  // NaN is caught on its own: an ordered comparison with it raises FE_INVALID under FP traps.
  const std::string field = "numerics.roe.entropy_fix: ";
  if (std::isnan(c.entropy_fix)) throw std::invalid_argument(field + "is not a number");
  if (c.entropy_fix < 0.0) {
    throw std::invalid_argument(field + std::to_string(c.entropy_fix) + " is below 0");
  }
  if (c.entropy_fix > 1.0) {
    throw std::invalid_argument(field + std::to_string(c.entropy_fix) + " is above 1");
  }
}

// Harten's fix: |lambda| for |lambda| >= delta, else (lambda^2 + delta^2) / (2 delta), which
// is continuous and C1 at delta and keeps |lambda| >= delta / 2 (no expansion shocks).
inline double harten_abs(double lambda, double delta) {
  const double a = std::abs(lambda);
  return a < delta ? (a * a + delta * delta) / (2.0 * delta) : a;
}

inline Cons roe_flux(const Prim& left,
                     const Prim& right,
                     const Vec3& area,
                     double grid_normal_speed,
                     const Gas& gas,
                     const RoeCoeffs& coeffs) {
  const double A = area.norm();
  if (A == 0.0) return Cons();  // a collapsed face carries no flux
  const Vec3 n = area / A;
  const double V_grid = grid_normal_speed / A;  // x_t . n

  // Roe averages, written symmetrically in left and right.
  const double sl = std::sqrt(left.rho());
  const double sr = std::sqrt(right.rho());
  const double wl = sl / (sl + sr);
  const double wr = sr / (sl + sr);
  const double H_l = total_enthalpy(left, gas);
  const double H_r = total_enthalpy(right, gas);
  const double rho = sl * sr;
  const Vec3 u = wl * left.velocity() + wr * right.velocity();
  const double H = wl * H_l + wr * H_r;
  const double q2 = u.squaredNorm();
  const double c2 = (gas.gamma - 1.0) * (H - 0.5 * q2);
  const double c = std::sqrt(c2);
  const double V = u.dot(n);
  const double V_rel = V - V_grid;

  // Jumps and wave strengths.
  const double d_rho = right.rho() - left.rho();
  const double d_p = right.p() - left.p();
  const Vec3 d_u = right.velocity() - left.velocity();
  const double d_V = d_u.dot(n);
  const double alpha_1 = (d_p - rho * c * d_V) / (2.0 * c2);  // V_rel - c wave
  const double alpha_5 = (d_p + rho * c * d_V) / (2.0 * c2);  // V_rel + c wave
  const double alpha_2 = d_rho - d_p / c2;                    // entropy wave

  // Eigenvalues; the entropy fix acts on the acoustic waves only.
  const double delta = coeffs.entropy_fix * (std::abs(V_rel) + c);
  const double l1 = harten_abs(V_rel - c, delta);
  const double l5 = harten_abs(V_rel + c, delta);
  const double l2 = std::abs(V_rel);

  // sum_k |lambda_k| alpha_k r_k, per unit area; the entropy and shear waves together.
  const double a1 = l1 * alpha_1;
  const double a5 = l5 * alpha_5;
  const double a2 = l2 * alpha_2;
  const Vec3 d_u_tangential = d_u - d_V * n;
  const double mass = a1 + a5 + a2;
  const Vec3 momentum = a1 * (u - c * n) + a5 * (u + c * n) + a2 * u + l2 * rho * d_u_tangential;
  const double energy =
      a1 * (H - c * V) + a5 * (H + c * V) + a2 * 0.5 * q2 + l2 * rho * (u.dot(d_u) - V * d_V);

  const Cons central = euler_flux(left, area, grid_normal_speed, gas) +
                       euler_flux(right, area, grid_normal_speed, gas);
  return 0.5 * central - (0.5 * A) * Cons(mass, momentum, energy);
}

// Four faces at once, lane by lane the same operations in the same order as the one-face
// kernels above, so that each lane gives their bits (tests/solver/roe_test.cpp). Harten's branch
// is a select of both sides.
inline Lanes harten_abs(Lanes lambda, Lanes delta) {
  const Lanes a = magnitude(lambda);
  return a < delta ? (a * a + delta * delta) / (2.0 * delta) : a;
}

// euler_flux of four primitive states.
inline Vec5Lanes euler_flux(const Vec5Lanes& w,
                            const Vec3Lanes& area,
                            Lanes grid_normal_speed,
                            const Gas& gas) {
  const Lanes rho = w[0];
  const Lanes p = w[4];
  const Vec3Lanes vel{{w[1], w[2], w[3]}};
  const Lanes V = dot(vel, area);
  const Lanes V_rel = V - grid_normal_speed;
  const Lanes rho_E = p / (gas.gamma - 1.0) + 0.5 * rho * dot(vel, vel);
  Vec5Lanes f;
  f.c[0] = rho * V_rel;
  for (int d = 0; d < 3; ++d) f.c[1 + d] = rho * V_rel * vel[d] + p * area[d];
  f.c[4] = rho_E * V_rel + p * V;
  return f;
}

// Roe's flux of four faces; a collapsed face's lane is zero (it divides by 1 instead of its zero
// area, so that no lane raises FE_INVALID).
inline Vec5Lanes roe_flux(const Vec5Lanes& left,
                          const Vec5Lanes& right,
                          const Vec3Lanes& area,
                          Lanes grid_normal_speed,
                          const Gas& gas,
                          const RoeCoeffs& coeffs) {
  const Lanes A = square_root(dot(area, area));
  const LaneMask collapsed = A == 0.0;
  const Lanes divisor = collapsed ? broadcast(1.0) : A;
  const Vec3Lanes n{{area[0] / divisor, area[1] / divisor, area[2] / divisor}};
  const Lanes V_grid = grid_normal_speed / divisor;

  const Vec3Lanes vel_l{{left[1], left[2], left[3]}};
  const Vec3Lanes vel_r{{right[1], right[2], right[3]}};
  const Lanes sl = square_root(left[0]);
  const Lanes sr = square_root(right[0]);
  const Lanes wl = sl / (sl + sr);
  const Lanes wr = sr / (sl + sr);
  const double enthalpy_factor = gas.gamma / (gas.gamma - 1.0);
  const Lanes H_l = enthalpy_factor * left[4] / left[0] + 0.5 * dot(vel_l, vel_l);
  const Lanes H_r = enthalpy_factor * right[4] / right[0] + 0.5 * dot(vel_r, vel_r);
  const Lanes rho = sl * sr;
  const Vec3Lanes u{{wl * vel_l[0] + wr * vel_r[0],
                     wl * vel_l[1] + wr * vel_r[1],
                     wl * vel_l[2] + wr * vel_r[2]}};
  const Lanes H = wl * H_l + wr * H_r;
  const Lanes q2 = dot(u, u);
  const Lanes c2 = (gas.gamma - 1.0) * (H - 0.5 * q2);
  const Lanes c = square_root(c2);
  const Lanes V = dot(u, n);
  const Lanes V_rel = V - V_grid;

  const Lanes d_rho = right[0] - left[0];
  const Lanes d_p = right[4] - left[4];
  const Vec3Lanes d_u = vel_r - vel_l;
  const Lanes d_V = dot(d_u, n);
  const Lanes alpha_1 = (d_p - rho * c * d_V) / (2.0 * c2);
  const Lanes alpha_5 = (d_p + rho * c * d_V) / (2.0 * c2);
  const Lanes alpha_2 = d_rho - d_p / c2;

  const Lanes delta = coeffs.entropy_fix * (magnitude(V_rel) + c);
  const Lanes l1 = harten_abs(V_rel - c, delta);
  const Lanes l5 = harten_abs(V_rel + c, delta);
  const Lanes l2 = magnitude(V_rel);

  const Lanes a1 = l1 * alpha_1;
  const Lanes a5 = l5 * alpha_5;
  const Lanes a2 = l2 * alpha_2;
  const Lanes mass = a1 + a5 + a2;
  Lanes momentum[3];
  for (int d = 0; d < 3; ++d) {
    const Lanes d_u_tangential = d_u[d] - d_V * n[d];
    momentum[d] =
        a1 * (u[d] - c * n[d]) + a5 * (u[d] + c * n[d]) + a2 * u[d] + l2 * rho * d_u_tangential;
  }
  const Lanes energy =
      a1 * (H - c * V) + a5 * (H + c * V) + a2 * 0.5 * q2 + l2 * rho * (dot(u, d_u) - V * d_V);

  const Vec5Lanes flux_l = euler_flux(left, area, grid_normal_speed, gas);
  const Vec5Lanes flux_r = euler_flux(right, area, grid_normal_speed, gas);
  const Lanes half_area = 0.5 * A;
  const Lanes waves[5] = {mass, momentum[0], momentum[1], momentum[2], energy};
  Vec5Lanes f;
  for (int v = 0; v < 5; ++v) {
    const Lanes roe = 0.5 * (flux_l[v] + flux_r[v]) - half_area * waves[v];
    f.c[v] = collapsed ? broadcast(0.0) : roe;
  }
  return f;
}

}  // namespace rollsim::flux
