// SPDX-License-Identifier: MIT
#include "flux/roe.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "random_states.hpp"

namespace rollsim::flux {
namespace {

using rollsim::testing::random_prim;
using rollsim::testing::random_vector;

const Gas kGas;

// A skewed area vector: no component small, norm between about 0.1 and 5.
Vec3 skewed_area(std::mt19937& rng) {
  std::uniform_real_distribution<double> magnitude(0.05, 3.0);
  std::bernoulli_distribution sign(0.5);
  Vec3 S;
  for (int d = 0; d < 3; ++d) S[d] = (sign(rng) ? 1.0 : -1.0) * magnitude(rng);
  return S;
}

// A unit vector orthogonal to n.
Vec3 tangent_to(const Vec3& n, std::mt19937& rng) {
  std::normal_distribution<double> d;
  const Vec3 r(d(rng), d(rng), d(rng));
  return n.cross(r).normalized();
}

double scale(const Cons& f) { return f.q.cwiseAbs().maxCoeff(); }

// Max-norm distance relative to the size of the reference.
double relative_error(const Cons& f, const Cons& reference) {
  return (f - reference).q.cwiseAbs().maxCoeff() / std::max(scale(reference), 1e-300);
}

// Exact solution of the 1-D Riemann problem (rho, u, p) sampled on the face, x / t = 0
// (Toro, "Riemann Solvers and Numerical Methods for Fluid Dynamics", ch. 4).
struct State1d {
  double rho;
  double u;
  double p;
};

State1d exact_riemann_at_face(const State1d& l, const State1d& r, double gamma) {
  const double cl = std::sqrt(gamma * l.p / l.rho);
  const double cr = std::sqrt(gamma * r.p / r.rho);
  const double g1 = (gamma - 1.0) / (2.0 * gamma);
  // f_K(p) and its derivative for the wave facing state K.
  const auto f = [&](double p, const State1d& k, double c, double& df) {
    if (p > k.p) {
      const double A = 2.0 / ((gamma + 1.0) * k.rho);
      const double B = (gamma - 1.0) / (gamma + 1.0) * k.p;
      const double q = std::sqrt(A / (p + B));
      df = q * (1.0 - 0.5 * (p - k.p) / (p + B));
      return (p - k.p) * q;
    }
    df = 1.0 / (k.rho * c) * std::pow(p / k.p, -(gamma + 1.0) / (2.0 * gamma));
    return 2.0 * c / (gamma - 1.0) * (std::pow(p / k.p, g1) - 1.0);
  };
  double p = 0.5 * (l.p + r.p);
  for (int it = 0; it < 100; ++it) {
    double dfl = 0.0;
    double dfr = 0.0;
    const double F = f(p, l, cl, dfl) + f(p, r, cr, dfr) + (r.u - l.u);
    const double p_new = std::max(1e-12, p - F / (dfl + dfr));
    if (std::abs(p_new - p) < 1e-15 * p) break;
    p = p_new;
  }
  double dfl = 0.0;
  double dfr = 0.0;
  const double u_star = 0.5 * (l.u + r.u) + 0.5 * (f(p, r, cr, dfr) - f(p, l, cl, dfl));
  const double gm = (gamma - 1.0) / (gamma + 1.0);
  // Sample the left (s = +1) or, by mirroring, the right (s = -1) wave at x / t = 0.
  const auto sample = [&](const State1d& k, double c, double s) -> State1d {
    const double uk = s * k.u;
    const double us = s * u_star;
    if (p > k.p) {
      const double speed = uk - c * std::sqrt((gamma + 1.0) / (2.0 * gamma) * p / k.p + g1);
      if (speed >= 0.0) return k;
      const double rho = k.rho * (p / k.p + gm) / (gm * p / k.p + 1.0);
      return State1d{rho, u_star, p};
    }
    const double c_star = c * std::pow(p / k.p, g1);
    if (uk - c >= 0.0) return k;
    if (us - c_star <= 0.0) return State1d{k.rho * std::pow(p / k.p, 1.0 / gamma), u_star, p};
    const double c_fan = 2.0 / (gamma + 1.0) * (c + 0.5 * (gamma - 1.0) * uk);
    const double rho = k.rho * std::pow(c_fan / c, 2.0 / (gamma - 1.0));
    return State1d{rho, s * c_fan, k.p * std::pow(c_fan / c, 2.0 * gamma / (gamma - 1.0))};
  };
  return u_star >= 0.0 ? sample(l, cl, 1.0) : sample(r, cr, -1.0);
}

Prim along(const State1d& s, const Vec3& n) { return Prim(s.rho, s.u * n, s.p); }

TEST(Roe, ExactRiemannReferenceReproducesToro) {
  // Sod's problem (Toro's table 4.2, test 1 with u_L = 0): x / t = 0 lies in the left star
  // region, rho*_L = 0.42632, u* = 0.92745, p* = 0.30313.
  const State1d sod = exact_riemann_at_face({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, 1.4);
  EXPECT_NEAR(sod.rho, 0.42632, 1e-5);
  EXPECT_NEAR(sod.u, 0.92745, 1e-5);
  EXPECT_NEAR(sod.p, 0.30313, 1e-5);
  // Toro's test 1 (u_L = 0.75): the face is inside the left fan, at its sonic point
  // c = u = 2 / (gamma + 1) (c_L + (gamma - 1) / 2 u_L).
  const State1d fan = exact_riemann_at_face({1.0, 0.75, 1.0}, {0.125, 0.0, 0.1}, 1.4);
  const double cl = std::sqrt(1.4);
  const double c = (cl + 0.2 * 0.75) / 1.2;
  EXPECT_NEAR(fan.u, c, 1e-14);
  EXPECT_NEAR(fan.rho, std::pow(c / cl, 5.0), 1e-14);
  EXPECT_NEAR(fan.p, std::pow(c / cl, 7.0), 1e-14);
  // Mirror image: the same problem reflected gives the reflected state.
  const State1d mirrored = exact_riemann_at_face({0.125, 0.0, 0.1}, {1.0, -0.75, 1.0}, 1.4);
  EXPECT_NEAR(mirrored.u, -c, 1e-14);
  EXPECT_NEAR(mirrored.rho, fan.rho, 1e-14);
}

TEST(Roe, ConsistentWithThePhysicalFluxOnSkewedMovingFaces) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> grid_speed(-3.0, 3.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const Prim w = random_prim(rng);
    const Vec3 S = skewed_area(rng);
    const double g = trial % 2 == 0 ? 0.0 : grid_speed(rng);
    const Cons exact = euler_flux(w, S, g, kGas);
    EXPECT_LT(relative_error(roe_flux(w, w, S, g, kGas, RoeCoeffs{}), exact), 1e-13)
        << "trial " << trial;
  }
}

// Across a stationary contact or shear layer (same pressure, no normal velocity) the exact flux
// is the pressure force p S alone: no mass, no energy.
void expect_pressure_only_flux(const Prim& l, const Prim& r, const Vec3& S, int trial) {
  const Cons f = roe_flux(l, r, S, 0.0, kGas, RoeCoeffs{});
  const double p = l.p();
  const double tol = 1e-14 * (p + 1.0) * S.norm();
  const double kinetic = l.velocity().squaredNorm() + r.velocity().squaredNorm();
  EXPECT_NEAR(f.rho(), 0.0, tol) << "trial " << trial;
  EXPECT_LT((f.momentum() - p * S).norm(), tol) << "trial " << trial;
  EXPECT_NEAR(f.rho_E(), 0.0, tol * (1.0 + kinetic)) << "trial " << trial;
}

TEST(Roe, StationaryContactOnSkewedFacesIsExact) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> positive(0.1, 10.0);
  std::uniform_real_distribution<double> speed(-3.0, 3.0);
  for (int trial = 0; trial < 500; ++trial) {
    const Vec3 S = skewed_area(rng);
    const Vec3 n = S.normalized();
    const double p = positive(rng);
    // Density jump, same pressure, no normal velocity; the tangential velocity is arbitrary but
    // the same on both sides (a pure contact).
    const Vec3 ut = speed(rng) * tangent_to(n, rng);
    const Prim l(positive(rng), ut, p);
    const Prim r(positive(rng), ut, p);
    expect_pressure_only_flux(l, r, S, trial);
  }
}

TEST(Roe, ShearLayerOnSkewedFacesIsExact) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> positive(0.1, 10.0);
  std::uniform_real_distribution<double> speed(-3.0, 3.0);
  for (int trial = 0; trial < 500; ++trial) {
    const Vec3 S = skewed_area(rng);
    const Vec3 n = S.normalized();
    const double p = positive(rng);
    // Different tangential velocities (and densities) on the two sides.
    const Vec3 ul = speed(rng) * tangent_to(n, rng);
    const Vec3 ur = speed(rng) * tangent_to(n, rng);
    const Prim l(positive(rng), ul, p);
    const Prim r(positive(rng), ur, p);
    expect_pressure_only_flux(l, r, S, trial);
  }
}

TEST(Roe, ContactMovingWithTheFaceIsExact) {
  // A contact convected at the face's own normal speed: in the face's frame it is stationary,
  // so only the pressure terms of the moving face remain.
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> positive(0.1, 10.0);
  std::uniform_real_distribution<double> speed(-2.0, 2.0);
  for (int trial = 0; trial < 500; ++trial) {
    const Vec3 S = skewed_area(rng);
    const Vec3 n = S.normalized();
    const double p = positive(rng);
    const double vn = speed(rng);
    const Prim l(positive(rng), vn * n + speed(rng) * tangent_to(n, rng), p);
    const Prim r(positive(rng), vn * n + speed(rng) * tangent_to(n, rng), p);
    const double g = vn * S.norm();  // x_t . S with x_t . n = vn
    const Cons f = roe_flux(l, r, S, g, kGas, RoeCoeffs{});
    const double tol = 1e-13 * (p + 1.0) * S.norm();
    EXPECT_NEAR(f.rho(), 0.0, tol) << "trial " << trial;
    EXPECT_LT((f.momentum() - p * S).norm(), tol) << "trial " << trial;
    EXPECT_NEAR(f.rho_E(), p * g, 10.0 * tol) << "trial " << trial;
  }
}

// A state moving through the face at normal Mach number `mach` relative to the face.
Prim supersonic(std::mt19937& rng, const Vec3& n, double grid_speed_n, double mach) {
  std::uniform_real_distribution<double> positive(0.5, 2.0);
  std::uniform_real_distribution<double> speed(-1.0, 1.0);
  const double rho = positive(rng);
  const double p = positive(rng);
  const double c = std::sqrt(kGas.gamma * p / rho);
  return Prim(rho, (grid_speed_n + mach * c) * n + speed(rng) * tangent_to(n, rng), p);
}

TEST(Roe, SupersonicFlowIsUpwindedExactly) {
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> mach(1.5, 4.0);
  std::uniform_real_distribution<double> grid_speed(-1.0, 1.0);
  for (int trial = 0; trial < 1000; ++trial) {
    const Vec3 S = skewed_area(rng);
    const Vec3 n = S.normalized();
    const double gn = trial % 2 == 0 ? 0.0 : grid_speed(rng);
    const double g = gn * S.norm();
    // Left to right: the flux is the left state's.
    const Prim l = supersonic(rng, n, gn, mach(rng));
    const Prim r = supersonic(rng, n, gn, mach(rng));
    EXPECT_LT(relative_error(roe_flux(l, r, S, g, kGas, RoeCoeffs{}), euler_flux(l, S, g, kGas)),
              1e-13)
        << "trial " << trial;
    // Right to left: the right state's.
    const Prim l2 = supersonic(rng, n, gn, -mach(rng));
    const Prim r2 = supersonic(rng, n, gn, -mach(rng));
    EXPECT_LT(relative_error(roe_flux(l2, r2, S, g, kGas, RoeCoeffs{}), euler_flux(r2, S, g, kGas)),
              1e-13)
        << "trial " << trial;
  }
}

TEST(Roe, BarelySupersonicFlowIsUpwindedWithoutEntropyFix) {
  // Between Mach 1 and (1 + e) / (1 - e) Harten's fix touches the slow acoustic wave; with
  // e = 0 upwinding is exact down to the sonic point, as long as the Roe-averaged slow wave is
  // supersonic too (not implied by both states being supersonic when the jumps are strong), so
  // the jumps here are weak: within 5 per cent of a Mach 1.1 state.
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> jitter(0.95, 1.05);
  const RoeCoeffs no_fix{0.0};
  for (int trial = 0; trial < 500; ++trial) {
    const Vec3 S = skewed_area(rng);
    const Vec3 n = S.normalized();
    const Vec3 t = tangent_to(n, rng);
    const auto state = [&](double sign) {
      const double rho = jitter(rng);
      const double p = jitter(rng) / kGas.gamma;
      const double c = std::sqrt(kGas.gamma * p / rho);
      return Prim(rho, sign * 1.1 * c * jitter(rng) * n + 0.3 * jitter(rng) * t, p);
    };
    const Prim l = state(1.0);
    const Prim r = state(1.0);
    EXPECT_LT(relative_error(roe_flux(l, r, S, 0.0, kGas, no_fix), euler_flux(l, S, 0.0, kGas)),
              1e-13)
        << "trial " << trial;
    const Prim l2 = state(-1.0);
    const Prim r2 = state(-1.0);
    EXPECT_LT(relative_error(roe_flux(l2, r2, S, 0.0, kGas, no_fix), euler_flux(r2, S, 0.0, kGas)),
              1e-13)
        << "trial " << trial;
  }
}

TEST(Roe, RotatingStatesAndFaceTogetherRotatesTheFlux) {
  std::mt19937 rng(17);
  std::normal_distribution<double> d;
  std::uniform_real_distribution<double> angle(-3.1, 3.1);
  std::uniform_real_distribution<double> grid_speed(-2.0, 2.0);
  for (int trial = 0; trial < 1000; ++trial) {
    const Eigen::Matrix3d Q =
        Eigen::AngleAxisd(angle(rng), Vec3(d(rng), d(rng), d(rng)).normalized()).toRotationMatrix();
    const Prim l = random_prim(rng);
    const Prim r = random_prim(rng);
    const Vec3 S = skewed_area(rng);
    const double g = grid_speed(rng);  // x_t . S is invariant when x_t rotates with S
    const Cons f = roe_flux(l, r, S, g, kGas, RoeCoeffs{});
    const Prim lq(l.rho(), Q * l.velocity(), l.p());
    const Prim rq(r.rho(), Q * r.velocity(), r.p());
    const Cons fq = roe_flux(lq, rq, Q * S, g, kGas, RoeCoeffs{});
    const Cons expected(f.rho(), Q * f.momentum(), f.rho_E());
    EXPECT_LT(relative_error(fq, expected), 1e-13) << "trial " << trial;
  }
}

TEST(Roe, SwappingSidesAndFlippingTheFaceNegatesTheFlux) {
  std::mt19937 rng(18);
  std::uniform_real_distribution<double> grid_speed(-2.0, 2.0);
  for (int trial = 0; trial < 1000; ++trial) {
    const Prim l = random_prim(rng);
    const Prim r = random_prim(rng);
    const Vec3 S = skewed_area(rng);
    const double g = grid_speed(rng);
    const Cons f = roe_flux(l, r, S, g, kGas, RoeCoeffs{});
    const Cons f_flipped = roe_flux(r, l, -S, -g, kGas, RoeCoeffs{});
    EXPECT_LT(relative_error(-f_flipped, f), 1e-15) << "trial " << trial;
  }
}

TEST(Roe, HomogeneousOfDegreeOneInTheFace) {
  std::mt19937 rng(19);
  for (int trial = 0; trial < 200; ++trial) {
    const Prim l = random_prim(rng);
    const Prim r = random_prim(rng);
    const Vec3 S = skewed_area(rng);
    const double g = 0.3 * S.norm();
    const double a = 0.125 + trial * 0.05;
    EXPECT_LT(relative_error(roe_flux(l, r, a * S, a * g, kGas, RoeCoeffs{}),
                             a * roe_flux(l, r, S, g, kGas, RoeCoeffs{})),
              1e-13);
  }
}

TEST(Roe, CollapsedFaceCarriesExactlyNoFlux) {
  std::mt19937 rng(20);
  for (int trial = 0; trial < 100; ++trial) {
    const Cons f =
        roe_flux(random_prim(rng), random_prim(rng), Vec3::Zero(), 0.0, kGas, RoeCoeffs{});
    EXPECT_EQ(f, Cons());
    for (int v = 0; v < 5; ++v) EXPECT_FALSE(std::isnan(f[v]));
  }
}

TEST(Roe, HartenFixIsContinuousAndBoundedBelow) {
  const double delta = 0.3;
  EXPECT_DOUBLE_EQ(harten_abs(0.0, delta), 0.5 * delta);
  EXPECT_DOUBLE_EQ(harten_abs(-delta, delta), delta);
  EXPECT_DOUBLE_EQ(harten_abs(std::nextafter(delta, 0.0), delta), delta);
  EXPECT_EQ(harten_abs(-0.7, delta), 0.7);
  EXPECT_EQ(harten_abs(0.7, delta), 0.7);
  EXPECT_EQ(harten_abs(-0.1, 0.0), 0.1);
  EXPECT_EQ(harten_abs(0.0, 0.0), 0.0);
  for (double lam = -1.0; lam <= 1.0; lam += 0.01) {
    EXPECT_GE(harten_abs(lam, delta), 0.5 * delta);
    EXPECT_GE(harten_abs(lam, delta), std::abs(lam));
  }
}

// A stationary normal shock of upstream Mach number M read backwards: the subsonic downstream
// state on the left, the supersonic upstream state on the right, flowing left to right. It
// satisfies Rankine-Hugoniot with zero speed, so it is a steady but entropy-violating expansion
// shock; the exact solution of this Riemann problem is a transonic rarefaction. `shift` adds a
// uniform velocity to both states, which moves the sonic point off the face.
std::pair<State1d, State1d> expansion_shock(double M, double shift) {
  const double gamma = kGas.gamma;
  const State1d up{1.0, M, 1.0 / gamma};  // c = 1
  const double ratio_rho = (gamma + 1.0) * M * M / ((gamma - 1.0) * M * M + 2.0);
  const double ratio_p = 1.0 + 2.0 * gamma / (gamma + 1.0) * (M * M - 1.0);
  const State1d down{up.rho * ratio_rho, up.u / ratio_rho + shift, up.p * ratio_p};
  return {down, State1d{up.rho, up.u + shift, up.p}};
}

TEST(Roe, EntropyFixBreaksAStationaryExpansionShock) {
  // Without the fix Roe's scheme keeps the expansion shock (flux = F(L) = F(R)); with it the
  // flux moves towards the Godunov flux of the transonic rarefaction.
  const auto [down, up] = expansion_shock(1.5, 0.0);
  const Vec3 S(0.3, -0.7, 0.4);
  const Vec3 n = S.normalized();
  const Prim l = along(down, n);
  const Prim r = along(up, n);
  const Cons godunov =
      euler_flux(along(exact_riemann_at_face(down, up, kGas.gamma), n), S, 0.0, kGas);

  const Cons no_fix = roe_flux(l, r, S, 0.0, kGas, RoeCoeffs{0.0});
  EXPECT_LT(relative_error(no_fix, euler_flux(l, S, 0.0, kGas)), 1e-13);
  EXPECT_LT(relative_error(no_fix, euler_flux(r, S, 0.0, kGas)), 1e-13);

  const Cons fixed = roe_flux(l, r, S, 0.0, kGas, RoeCoeffs{});
  EXPECT_GT(relative_error(fixed, no_fix), 1e-3);  // the fix acts
  EXPECT_LT(relative_error(fixed, godunov), relative_error(no_fix, godunov));
  EXPECT_LT(std::abs(fixed.rho() - godunov.rho()), std::abs(no_fix.rho() - godunov.rho()));
}

TEST(Roe, TransonicRarefactionFluxIsContinuousAndCloserToGodunovWithTheFix) {
  // The expansion-shock pair shifted by s in [-0.3, 0.3]: the slow acoustic wave's Roe-averaged
  // speed is s, so the sweep takes it through the sonic point. With the fix the flux is finite
  // and continuous (the largest step between neighbouring samples halves when the sampling is
  // refined; a jump would not halve), and over the sweep it stays closer to the exact Godunov
  // flux than without the fix.
  const Vec3 S(-0.5, 0.2, 0.9);
  const Vec3 n = S.normalized();
  struct Sweep {
    double max_step = 0.0;
    double max_error = 0.0;  // relative to the Godunov flux
  };
  const auto sweep = [&](int samples, const RoeCoeffs& coeffs) {
    Sweep out;
    Cons previous;
    for (int k = 0; k <= samples; ++k) {
      const double shift = -0.3 + 0.6 * k / samples;
      const auto [l, r] = expansion_shock(1.5, shift);
      const Cons f = roe_flux(along(l, n), along(r, n), S, 0.0, kGas, coeffs);
      for (int v = 0; v < 5; ++v) EXPECT_TRUE(std::isfinite(f[v]));
      const Cons godunov =
          euler_flux(along(exact_riemann_at_face(l, r, kGas.gamma), n), S, 0.0, kGas);
      out.max_error = std::max(out.max_error, relative_error(f, godunov));
      if (k > 0) out.max_step = std::max(out.max_step, (f - previous).q.cwiseAbs().maxCoeff());
      previous = f;
    }
    return out;
  };
  const Sweep coarse = sweep(500, RoeCoeffs{});
  const Sweep fine = sweep(1000, RoeCoeffs{});
  const Sweep no_fix = sweep(1000, RoeCoeffs{0.0});
  EXPECT_GT(coarse.max_step, 0.0);
  EXPECT_LT(fine.max_step, 0.55 * coarse.max_step);
  EXPECT_LT(fine.max_error, 0.6 * no_fix.max_error);
}

TEST(Roe, ValidateRejectsNegativeEntropyFixNamingTheField) {
  EXPECT_NO_THROW(validate(RoeCoeffs{}));
  EXPECT_NO_THROW(validate(RoeCoeffs{0.0}));
  try {
    validate(RoeCoeffs{-0.1});
    FAIL() << "entropy_fix -0.1 accepted";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("numerics.roe.entropy_fix"), std::string::npos) << message;
    EXPECT_NE(message.find("below 0"), std::string::npos) << message;
  }
  EXPECT_THROW(validate(RoeCoeffs{std::nan("")}), std::invalid_argument);
  EXPECT_THROW(validate(RoeCoeffs{1.5}), std::invalid_argument);
}

// Harten's fix of four eigenvalues at once: each lane has the one-lambda bits on either side of
// delta, at delta and with delta = 0.
TEST(Roe, HartenFixOfFourEigenvaluesIsEachOnesOwn) {
  std::mt19937 rng(43);
  std::uniform_real_distribution<double> d(-2.0, 2.0);
  int fixed = 0;
  int exact = 0;
  for (int n = 0; n < 400; ++n) {
    Lanes lambda;
    Lanes delta;
    for (int l = 0; l < kLanes; ++l) {
      lambda[l] = d(rng);
      delta[l] = (n + l) % 6 == 0 ? 0.0 : (n + l) % 6 == 1 ? std::abs(lambda[l]) : std::abs(d(rng));
    }
    const Lanes a = harten_abs(lambda, delta);
    for (int l = 0; l < kLanes; ++l) {
      const double alone = harten_abs(lambda[l], delta[l]);
      EXPECT_EQ(std::bit_cast<std::uint64_t>(a[l]), std::bit_cast<std::uint64_t>(alone));
      (alone == std::abs(lambda[l]) ? exact : fixed) += 1;
    }
  }
  EXPECT_GT(fixed, 100);
  EXPECT_GT(exact, 100);
}

// The sweep takes Roe's flux of four faces at once: each lane gets exactly the one-face kernel's
// bits, whatever the other lanes hold, on fixed and moving faces, collapsed faces (zero flux),
// equal states, near-sonic faces where Harten's fix acts and faces where it does not, and with
// the fix off.
TEST(Roe, FluxOfFourFacesIsEachFacesOwn) {
  std::mt19937 rng(47);
  std::uniform_real_distribution<double> near_one(0.9, 1.1);
  const std::array<RoeCoeffs, 3> coeffs{RoeCoeffs{}, RoeCoeffs{0.0}, RoeCoeffs{0.3}};
  const auto bits = [](double x) { return std::bit_cast<std::uint64_t>(x); };
  int entropy_fixed = 0;
  int unfixed = 0;
  int collapsed = 0;
  for (int n = 0; n < 600; ++n) {
    const RoeCoeffs& c = coeffs[n % coeffs.size()];
    std::array<Prim, kLanes> left;
    std::array<Prim, kLanes> right;
    std::array<Vec3, kLanes> areas;
    std::array<double, kLanes> speeds;
    for (int l = 0; l < kLanes; ++l) {
      areas[l] = (n + l) % 13 == 0 ? Vec3::Zero() : random_vector(rng);
      speeds[l] = (n + l) % 3 == 0 ? 0.0 : 0.4 * areas[l].norm();
      left[l] = random_prim(rng);
      if ((n + l) % 4 == 1 && !areas[l].isZero(0.0)) {
        // Normal velocity relative to the face about the speed of sound: a sonic point.
        const Vec3 normal = areas[l].normalized();
        const double V_grid = speeds[l] / areas[l].norm();
        const Vec3 u = left[l].velocity();
        const double V = near_one(rng) * sound_speed(left[l], kGas) + V_grid;
        left[l] = Prim(left[l].rho(), u + (V - u.dot(normal)) * normal, left[l].p());
        for (int v = 0; v < 5; ++v) right[l][v] = near_one(rng) * left[l][v];
      } else {
        right[l] = (n + l) % 7 == 0 ? left[l] : random_prim(rng);
      }
    }
    const auto state = [](const std::array<Prim, kLanes>& w) {
      Vec5Lanes q{};
      for (int v = 0; v < 5; ++v) {
        for (int l = 0; l < kLanes; ++l) q.c[v][l] = w[l][v];
      }
      return q;
    };
    const auto component = [&](int d) {
      Lanes x;
      for (int l = 0; l < kLanes; ++l) x[l] = areas[l][d];
      return x;
    };
    const Vec3Lanes area{{component(0), component(1), component(2)}};
    const Lanes g{speeds[0], speeds[1], speeds[2], speeds[3]};
    const Vec5Lanes f = roe_flux(state(left), state(right), area, g, kGas, c);
    for (int l = 0; l < kLanes; ++l) {
      const Cons alone = roe_flux(left[l], right[l], areas[l], speeds[l], kGas, c);
      for (int v = 0; v < 5; ++v) {
        EXPECT_EQ(bits(f[v][l]), bits(alone[v])) << "lane " << l << ", component " << v;
      }
      if (areas[l].isZero(0.0)) {
        ++collapsed;
      } else if (c.entropy_fix > 0.0) {
        const Cons no_fix = roe_flux(left[l], right[l], areas[l], speeds[l], kGas, RoeCoeffs{0.0});
        (alone == no_fix ? unfixed : entropy_fixed) += 1;
      }
    }
  }
  EXPECT_GT(entropy_fixed, 100);
  EXPECT_GT(unfixed, 100);
  EXPECT_GT(collapsed, 100);
}

}  // namespace
}  // namespace rollsim::flux
