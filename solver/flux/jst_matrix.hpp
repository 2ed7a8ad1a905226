// SPDX-License-Identifier: MIT
// JST with matrix dissipation (Swanson and Turkel 1992): the blended 2nd/4th differences of
// flux/jst.hpp scaled wave by wave instead of by the spectral radius,
//
//   d_{i+1/2} = lambda |A| / rho(A) [eps2 (w_{i+1} - w_i) - eps4 (w_{i+2} - 3 w_{i+1} + ...)],
//
// |A| = R |Lambda| R^-1 the absolute flux Jacobian through the face at the average of its two
// cells' primitive states, rho(A) its spectral radius and lambda the scalar scheme's coefficient.
// Each wave is damped at its own speed, so the entropy and shear waves, slow in the core of a
// vortex, get less dissipation than the scalar scheme gives them at |u . S| + c |S|. The
// eigenvalues are bounded below by fractions of the spectral radius (Swanson and Turkel's V_n
// for the acoustic ones, V_l for the convective one), so that the dissipation does not vanish
// at stagnation and sonic points. Their 0.25 and 0.025 stalled on the `coarse` wing near 3.5
// orders (C_L 0.658 against the scalar scheme's 0.594); with 0.25 for both (the case's default)
// it converges 6 orders in 291 cycles to C_L 0.623.
#pragma once

#include <algorithm>
#include <cmath>

#include "core/state.hpp"
#include "core/vec3.hpp"
#include "flux/jst.hpp"

namespace rollsim::flux {

// The least eigenvalues, fractions of the face's spectral radius (numerics.matrix).
struct EigenvalueFloors {
  double acoustic;
  double convective;

  bool operator==(const EigenvalueFloors&) const = default;
};

// |A| dU per unit area of the face, and the face's spectral radius per unit area |V_rel| + c.
struct FaceWaves {
  Cons absolute_jacobian_times;
  double radius;
};

// The wave decomposition of Roe's scheme applied to an increment of the conservative variables
// (rho E in the energy component) instead of to a jump of primitive ones, through a face of
// unit normal n moving with normal speed V_grid = x_t . n, at the face state w_face.
inline FaceWaves face_waves(const Prim& w_face,
                            const Cons& du,
                            const Vec3& n,
                            double V_grid,
                            const EigenvalueFloors& floors,
                            const Gas& gas) {
  const double rho = w_face.rho();
  const Vec3 u = w_face.velocity();
  const double q2 = u.squaredNorm();
  const double c2 = gas.gamma * w_face.p() / rho;
  const double c = std::sqrt(c2);
  const double H = c2 / (gas.gamma - 1.0) + 0.5 * q2;
  const double V = u.dot(n);
  const double V_rel = V - V_grid;

  // The increment's waves: rho dV, dp, and rho du without its normal part.
  const Vec3 dm = du.momentum();
  const double rho_dV = dm.dot(n) - V * du.rho();
  const double dp = (gas.gamma - 1.0) * (du.rho_E() - u.dot(dm) + 0.5 * q2 * du.rho());
  const Vec3 rho_du_tangential = (dm - du.rho() * u) - rho_dV * n;
  const double alpha_1 = (dp - c * rho_dV) / (2.0 * c2);  // V_rel - c wave
  const double alpha_5 = (dp + c * rho_dV) / (2.0 * c2);  // V_rel + c wave
  const double alpha_2 = du.rho() - dp / c2;              // entropy wave

  const double radius = std::abs(V_rel) + c;
  const double l1 = std::max(std::abs(V_rel - c), floors.acoustic * radius);
  const double l5 = std::max(std::abs(V_rel + c), floors.acoustic * radius);
  const double l2 = std::max(std::abs(V_rel), floors.convective * radius);

  const double a1 = l1 * alpha_1;
  const double a5 = l5 * alpha_5;
  const double a2 = l2 * alpha_2;
  const double mass = a1 + a5 + a2;
  const Vec3 momentum = a1 * (u - c * n) + a5 * (u + c * n) + a2 * u + l2 * rho_du_tangential;
  const double energy =
      a1 * (H - c * V) + a5 * (H + c * V) + a2 * 0.5 * q2 + l2 * u.dot(rho_du_tangential);
  return {Cons(mass, momentum, energy), radius};
}

// The face's dissipative flux from its four-cell stencil (conservative wm1 .. wp2, primitive
// of the face's two cells w_left = cell i, w_right = cell i + 1) and the face sensor nu, with
// lambda the scalar scheme's coefficient (the Martinelli-scaled radius of the face, from its
// cells, flux/jst.hpp): |A| / rho(A) shares it out over the waves, rho(A) = (|V_rel| + c) |S|
// the face's own spectral radius, so the face area cancels. Taking the scale from the cells and
// not from the face alone keeps the scalar scheme's directional scaling and its treatment of
// the collapsed faces at the apex, beside which the faces' own radii are far smaller than their
// cells'; without it the scheme diverged on the `coarse` wing. With all eigenvalues at the
// spectral radius this is the scalar dissipation.
[[gnu::always_inline]] inline Cons jst_matrix_dissipation(const JstCoeffs& c,
                                                          const EigenvalueFloors& floors,
                                                          double lambda,
                                                          double nu,
                                                          const Cons& wm1,
                                                          const Cons& w0,
                                                          const Cons& wp1,
                                                          const Cons& wp2,
                                                          const Prim& w_left,
                                                          const Prim& w_right,
                                                          const Vec3& area,
                                                          double grid_normal_speed,
                                                          const Gas& gas) {
  const double A = area.norm();
  if (A == 0.0) return Cons();
  const Prim w_face(Vec5(0.5 * (w_left.q + w_right.q)));
  const JstWeights e = jst_weights(c, nu);
  const Cons blended = jst_blended_differences(1.0, e.eps2, e.eps4, wm1, w0, wp1, wp2);
  const FaceWaves waves = face_waves(w_face, blended, area / A, grid_normal_speed / A, floors, gas);
  return (lambda / waves.radius) * waves.absolute_jacobian_times;
}

}  // namespace rollsim::flux
