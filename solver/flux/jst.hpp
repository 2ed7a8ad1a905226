// SPDX-License-Identifier: MIT
// Jameson-Schmidt-Turkel central scheme for one face (testcase.md 5): the central flux, the
// pressure sensor, the blended 2nd/4th-difference dissipation and Martinelli's directional
// scaling of the spectral radius. The face's numerical flux is
//
//   F_{i+1/2} = jst_central_flux(w_i, w_{i+1}) - d_{i+1/2},
//
// d_{i+1/2} from jst_dissipation with lambda = (phi_i + phi_{i+1}) / 2, phi the Martinelli-scaled
// cell radius in the face's direction, and nu = max(nu_i, nu_{i+1}) (jst_face_sensor).
// The dissipation acts on the conservative variables with rho E in the energy component (as
// design.md writes it), so the kernel needs nothing but the four Cons of the stencil.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "core/lanes.hpp"
#include "core/state.hpp"
#include "core/vec3.hpp"

namespace rollsim::flux {

// The paper's symbols. No defaults here: the user's defaults (vis2 = 0.5, vis4 = 2) live in the
// case, and from_vis is the one place that turns them into kappa2 and kappa4.
struct JstCoeffs {
  double kappa2;  // 2nd-difference (shock) coefficient, kappa2 = vis2
  double kappa4;  // 4th-difference background coefficient, kappa4 = vis4 / 64

  bool operator==(const JstCoeffs&) const = default;
};

// kappa2 = vis2, kappa4 = vis4 / 64 (testcase.md 5: vis4 = 2 is the classical 1/32).
// Throws std::invalid_argument naming numerics.dissipation.vis2 or .vis4 if one is negative.
inline JstCoeffs from_vis(double vis2, double vis4) {
  // NaN is caught on its own: an ordered comparison with it raises FE_INVALID under FP traps.
  const auto check = [](const char* name, double value) {
    const std::string field = std::string("numerics.dissipation.") + name + ": ";
    if (std::isnan(value)) throw std::invalid_argument(field + "is not a number");
    if (value < 0.0) throw std::invalid_argument(field + std::to_string(value) + " is below 0");
  };
  check("vis2", vis2);
  check("vis4", vis4);
  return JstCoeffs{vis2, vis4 / 64.0};
}

// Martinelli's exponent zeta (Martinelli 1987): the usual choice.
inline constexpr double kMartinelliZeta = 2.0 / 3.0;

// The central part: the average of the two physical fluxes, (F(w_L) + F(w_R)) / 2, not the flux
// of the average state. It is the same central part as roe_flux's, so the two schemes differ
// only in their dissipation, and it is exact for a uniform state on any moving face.
// The cell states come in both forms (u = to_cons(w)) and rho E is taken from u. Written
// component by component into `flux`, the five numbers held until all are known: assembling
// each side's flux as a vector, or returning the sum by value, stalls on store forwarding when
// the scalar results are read back as vectors, and this is the innermost kernel of the solver.
[[gnu::always_inline]] inline void jst_central_flux(const Cons& u_left,
                                                    const Prim& w_left,
                                                    const Cons& u_right,
                                                    const Prim& w_right,
                                                    const Vec3& area,
                                                    double grid_normal_speed,
                                                    Cons& flux) {
  const double V_l = w_left.u() * area[0] + w_left.v() * area[1] + w_left.w() * area[2];
  const double V_r = w_right.u() * area[0] + w_right.v() * area[1] + w_right.w() * area[2];
  const double mass_l = w_left.rho() * (V_l - grid_normal_speed);
  const double mass_r = w_right.rho() * (V_r - grid_normal_speed);
  const double p_l = w_left.p();
  const double p_r = w_right.p();
  const auto momentum = [&](int d) {
    return 0.5 *
           ((mass_l * w_left[1 + d] + p_l * area[d]) + (mass_r * w_right[1 + d] + p_r * area[d]));
  };
  const double mass = 0.5 * (mass_l + mass_r);
  const double momentum_x = momentum(0);
  const double momentum_y = momentum(1);
  const double momentum_z = momentum(2);
  const double energy = 0.5 * ((u_left.rho_E() * (V_l - grid_normal_speed) + p_l * V_l) +
                               (u_right.rho_E() * (V_r - grid_normal_speed) + p_r * V_r));
  flux.q[0] = mass;
  flux.q[1] = momentum_x;
  flux.q[2] = momentum_y;
  flux.q[3] = momentum_z;
  flux.q[4] = energy;
}

// The same from primitive states alone, rho E from to_cons: one kernel for the solver and its
// tests.
inline Cons jst_central_flux(const Prim& w_left,
                             const Prim& w_right,
                             const Vec3& area,
                             double grid_normal_speed,
                             const Gas& gas) {
  Cons flux;
  jst_central_flux(
      to_cons(w_left, gas), w_left, to_cons(w_right, gas), w_right, area, grid_normal_speed, flux);
  return flux;
}

// The same for four faces at once, lane by lane the same operations in the same order, so that
// each lane gives the one-face kernel's bits (tests/solver/jst_test.cpp): the primitive states
// and rho E of the cells on either side, the faces' areas and grid speeds.
inline Vec5Lanes jst_central_flux(Lanes rho_E_left,
                                  const Vec5Lanes& w_left,
                                  Lanes rho_E_right,
                                  const Vec5Lanes& w_right,
                                  const Vec3Lanes& area,
                                  Lanes grid_normal_speed) {
  const Lanes V_l = w_left[1] * area[0] + w_left[2] * area[1] + w_left[3] * area[2];
  const Lanes V_r = w_right[1] * area[0] + w_right[2] * area[1] + w_right[3] * area[2];
  const Lanes mass_l = w_left[0] * (V_l - grid_normal_speed);
  const Lanes mass_r = w_right[0] * (V_r - grid_normal_speed);
  const Lanes p_l = w_left[4];
  const Lanes p_r = w_right[4];
  Vec5Lanes flux;
  flux.c[0] = 0.5 * (mass_l + mass_r);
  for (int d = 0; d < 3; ++d) {
    flux.c[1 + d] = 0.5 * ((mass_l * w_left[1 + d] + p_l * area[d]) +
                           (mass_r * w_right[1 + d] + p_r * area[d]));
  }
  flux.c[4] = 0.5 * ((rho_E_left * (V_l - grid_normal_speed) + p_l * V_l) +
                     (rho_E_right * (V_r - grid_normal_speed) + p_r * V_r));
  return flux;
}

// nu_i = |p_{i+1} - 2 p_i + p_{i-1}| / (p_{i+1} + 2 p_i + p_{i-1}), in [0, 1) for p > 0;
// zero for linear pressure, O(1) at a shock.
inline double jst_pressure_sensor(double p_m1, double p0, double p_p1) {
  const double outer = p_p1 + p_m1;  // summed first, so the sensor is symmetric bit for bit
  return std::abs(outer - 2.0 * p0) / (outer + 2.0 * p0);
}

// The sensor at face i+1/2: the larger of its two cells' sensors (standard JST).
inline double jst_face_sensor(double nu_i, double nu_ip1) { return std::max(nu_i, nu_ip1); }

// Component v of scale [eps2 (w_{i+1} - w_i) - eps4 (w_{i+2} - 3 w_{i+1} + 3 w_i - w_{i-1})], the
// blended differences of JST's dissipation, for one face (T = double) or four in lanes
// (T = Lanes): one formula, so that a lane has the one face's bits. The third difference is
// taken from first differences, (D+ + D-) - 2 D0: exactly zero for a uniform state and exactly
// antisymmetric under mirroring the stencil.
template <class T, class State>
[[gnu::always_inline]] inline T jst_blended_difference(T scale,
                                                       T eps2,
                                                       T eps4,
                                                       const State& wm1,
                                                       const State& w0,
                                                       const State& wp1,
                                                       const State& wp2,
                                                       int v) {
  const T d_minus = w0[v] - wm1[v];
  const T d0 = wp1[v] - w0[v];
  const T d_plus = wp2[v] - wp1[v];
  return scale * (eps2 * d0 - eps4 * ((d_plus + d_minus) - 2.0 * d0));
}

// All five components, with no state-sized temporaries: their scalar stores read back as
// vectors stalled the sweep.
[[gnu::always_inline]] inline Cons jst_blended_differences(double scale,
                                                           double eps2,
                                                           double eps4,
                                                           const Cons& wm1,
                                                           const Cons& w0,
                                                           const Cons& wp1,
                                                           const Cons& wp2) {
  Vec5 d;
  for (int v = 0; v < 5; ++v)
    d[v] = jst_blended_difference(scale, eps2, eps4, wm1, w0, wp1, wp2, v);
  return Cons(d);
}

// eps2 = kappa2 nu and eps4 = max(0, kappa4 - eps2): the background 4th difference switches off
// where the shock term takes over.
struct JstWeights {
  double eps2;
  double eps4;
};

inline JstWeights jst_weights(const JstCoeffs& c, double nu) {
  const double eps2 = c.kappa2 * nu;
  return {eps2, std::max(0.0, c.kappa4 - eps2)};
}

// d_{i+1/2} = lambda [eps2 (w_{i+1} - w_i) - eps4 (w_{i+2} - 3 w_{i+1} + 3 w_i - w_{i-1})]
// with the weights of jst_weights. lambda is the scaled spectral radius of the face (it carries
// the face area); nu is the face sensor.
[[gnu::always_inline]] inline Cons jst_dissipation(const JstCoeffs& c,
                                                   double lambda,
                                                   double nu,
                                                   const Cons& wm1,
                                                   const Cons& w0,
                                                   const Cons& wp1,
                                                   const Cons& wp2) {
  const JstWeights e = jst_weights(c, nu);
  return jst_blended_differences(lambda, e.eps2, e.eps4, wm1, w0, wp1, wp2);
}

// The sensors and the dissipation of four faces at once, lane by lane the same operations in the
// same order as the one-face kernels above, so that each lane gives those kernels' bits
// (tests/solver/jst_test.cpp). The sweep loads the stencils of four neighbouring faces into the
// lanes; the arithmetic, which the one-face kernel does in scalars and part vectors, then runs
// in full vectors.
inline Lanes jst_pressure_sensor(Lanes p_m1, Lanes p0, Lanes p_p1) {
  const Lanes outer = p_p1 + p_m1;
  return magnitude(outer - 2.0 * p0) / (outer + 2.0 * p0);
}

inline Lanes jst_face_sensor(Lanes nu_i, Lanes nu_ip1) { return larger(nu_i, nu_ip1); }

inline Vec5Lanes jst_dissipation(const JstCoeffs& c,
                                 Lanes lambda,
                                 Lanes nu,
                                 const Vec5Lanes& wm1,
                                 const Vec5Lanes& w0,
                                 const Vec5Lanes& wp1,
                                 const Vec5Lanes& wp2) {
  const Lanes eps2 = c.kappa2 * nu;
  const Lanes eps4 = larger(broadcast(0.0), c.kappa4 - eps2);  // std::max(0.0, ...)'s rule
  Vec5Lanes d;
  for (int v = 0; v < 5; ++v)
    d.c[v] = jst_blended_difference(lambda, eps2, eps4, wm1, w0, wp1, wp2, v);
  return d;
}

// phi = lambda_dir (1 + (lambda_1 / lambda_dir)^zeta + (lambda_2 / lambda_dir)^zeta): the cell's
// spectral radius in one direction scaled by those of the other two (Martinelli), written as
// lambda_dir + lambda_dir^(1 - zeta) (lambda_1^zeta + lambda_2^zeta) so that it is finite (0)
// for lambda_dir = 0. Equal radii give 3 lambda; it increases with each argument for zeta in
// [0, 1]. The face value is the average of its two cells' phi.
inline double martinelli_scaled_radius(double lambda_dir,
                                       double lambda_other1,
                                       double lambda_other2,
                                       double zeta) {
  return lambda_dir + std::pow(lambda_dir, 1.0 - zeta) *
                          (std::pow(lambda_other1, zeta) + std::pow(lambda_other2, zeta));
}

// The cube root of x >= 0 (NaN and infinity returned as they are) to a few units in the last
// place: a first guess from the exponent bits divided by three (within 4 %), then three Halley
// steps, each of which cubes the relative error. libm's cbrt, exact to the last bit, cost as
// much as the rest of the time-step update. Four at a time: the Halley steps are a chain of
// dependent divisions, whose latency the lanes share.
inline Lanes cube_root(Lanes x) {
  constexpr std::uint64_t kThirdOfTheExponentBias = 0x2A9F7893782DA1CEull;
  const LaneBits guess = std::bit_cast<LaneBits>(x) / 3 + kThirdOfTheExponentBias;
  Lanes y = std::bit_cast<Lanes>(guess);
  for (int step = 0; step < 3; ++step) {
    const Lanes y3 = y * y * y;
    y *= (y3 + 2.0 * x) / (2.0 * y3 + x);
  }
  const auto finite = (x - x) == 0.0;  // false for infinity and NaN
  return (x != 0.0 && finite) ? y : x;
}

inline double cube_root(double x) { return cube_root(broadcast(x))[0]; }

// The three scaled radii (phi_i, phi_j, phi_k) of four cells for zeta = 2/3, from three cube
// roots instead of six powers: lambda^(1/3) = c, lambda^(2/3) = c^2. Agrees with
// martinelli_scaled_radius(..., kMartinelliZeta) to round-off (tests/solver/jst_test.cpp).
inline Vec3Lanes martinelli_scaled_radii(const Vec3Lanes& lambda) {
  const Lanes ci = cube_root(lambda[0]);
  const Lanes cj = cube_root(lambda[1]);
  const Lanes ck = cube_root(lambda[2]);
  return {{lambda[0] + ci * (cj * cj + ck * ck),
           lambda[1] + cj * (ci * ci + ck * ck),
           lambda[2] + ck * (ci * ci + cj * cj)}};
}

inline Vec3 martinelli_scaled_radii(const Vec3& lambda) {
  const Vec3Lanes phi = martinelli_scaled_radii(
      Vec3Lanes{{broadcast(lambda[0]), broadcast(lambda[1]), broadcast(lambda[2])}});
  return Vec3(phi[0][0], phi[1][0], phi[2][0]);
}

}  // namespace rollsim::flux
