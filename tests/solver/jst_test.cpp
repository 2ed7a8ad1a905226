// SPDX-License-Identifier: MIT
#include "flux/jst.hpp"

#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>

#include "random_states.hpp"

namespace rollsim::flux {
namespace {

using rollsim::testing::random_prim;
using rollsim::testing::random_vector;

const Gas kGas;
const JstCoeffs kPaper = from_vis(0.5, 2.0);

Cons random_cons(std::mt19937& rng) { return to_cons(random_prim(rng), kGas); }

TEST(Jst, FromVisIsThePaperConvention) {
  const JstCoeffs c = from_vis(0.5, 2.0);
  EXPECT_EQ(c.kappa2, 0.5);
  EXPECT_EQ(c.kappa4, 1.0 / 32.0);
  EXPECT_EQ(from_vis(0.5, 1.75).kappa4, 1.75 / 64.0);
  EXPECT_EQ(from_vis(0.0, 0.0), (JstCoeffs{0.0, 0.0}));
}

TEST(Jst, FromVisRejectsNegativeCoefficientsNamingTheField) {
  const auto message = [](double vis2, double vis4) {
    try {
      from_vis(vis2, vis4);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(-0.1, 2.0).find("numerics.dissipation.vis2"), std::string::npos);
  EXPECT_NE(message(0.5, -1.0).find("numerics.dissipation.vis4: -1"), std::string::npos);
  EXPECT_NE(message(0.5, std::nan("")).find("numerics.dissipation.vis4"), std::string::npos);
}

TEST(Jst, CentralFluxIsConsistent) {
  std::mt19937 rng(31);
  for (int trial = 0; trial < 500; ++trial) {
    const Prim w = random_prim(rng);
    const Vec3 S = random_vector(rng);
    const double g = trial % 2 == 0 ? 0.0 : 0.4 * S.norm();
    EXPECT_EQ(jst_central_flux(w, w, S, g, kGas), euler_flux(w, S, g, kGas));
  }
}

TEST(Jst, CentralFluxAveragesThePhysicalFluxes) {
  std::mt19937 rng(32);
  for (int trial = 0; trial < 200; ++trial) {
    const Prim l = random_prim(rng);
    const Prim r = random_prim(rng);
    const Vec3 S = random_vector(rng);
    const double g = -0.3;
    const Cons expected = 0.5 * (euler_flux(l, S, g, kGas) + euler_flux(r, S, g, kGas));
    EXPECT_LT((jst_central_flux(l, r, S, g, kGas) - expected).q.norm(), 1e-15 * expected.q.norm());
    // ... and is conservative: the neighbour sees the opposite flux through -S.
    EXPECT_EQ(jst_central_flux(r, l, -S, -g, kGas), -jst_central_flux(l, r, S, g, kGas));
  }
}

TEST(Jst, DissipationOfAUniformStateIsExactlyZero) {
  std::mt19937 rng(33);
  for (int trial = 0; trial < 100; ++trial) {
    const Cons u = random_cons(rng);
    EXPECT_EQ(jst_dissipation(kPaper, 2.5, 0.3, u, u, u, u), Cons());
    EXPECT_EQ(jst_dissipation(kPaper, 2.5, 0.0, u, u, u, u), Cons());
  }
}

TEST(Jst, FourthDifferenceVanishesOnLinearAndQuadraticData) {
  std::mt19937 rng(34);
  for (int trial = 0; trial < 200; ++trial) {
    const Cons a = random_cons(rng);
    const Cons b = random_cons(rng);
    const Cons q = random_cons(rng);
    const auto w = [&](double i) { return a + i * b + (i * i) * q; };
    const double lambda = 1.7;
    // nu = 0: only the 4th-difference term, whose third difference of a quadratic is zero.
    const Cons d = jst_dissipation(kPaper, lambda, 0.0, w(-1), w(0), w(1), w(2));
    const double size = a.q.norm() + b.q.norm() + 4.0 * q.q.norm();
    EXPECT_LT(d.q.norm(), 1e-14 * lambda * size) << "trial " << trial;
    // nu > 0: what is left is the 2nd-difference term, lambda eps2 (w_{i+1} - w_i).
    const double nu = 0.02;
    const Cons d2 = jst_dissipation(kPaper, lambda, nu, w(-1), w(0), w(1), w(2));
    const Cons expected = (lambda * kPaper.kappa2 * nu) * (w(1) - w(0));
    EXPECT_LT((d2 - expected).q.norm(), 1e-14 * lambda * size) << "trial " << trial;
  }
}

TEST(Jst, DissipationMatchesTheFormulaAndIsLinearInLambda) {
  std::mt19937 rng(35);
  const Cons wm1 = random_cons(rng);
  const Cons w0 = random_cons(rng);
  const Cons wp1 = random_cons(rng);
  const Cons wp2 = random_cons(rng);
  const double nu = 0.01;
  const double eps2 = 0.5 * nu;
  const double eps4 = 1.0 / 32.0 - eps2;
  const Vec5 expected =
      3.0 * (eps2 * (wp1.q - w0.q) - eps4 * (wp2.q - 3.0 * wp1.q + 3.0 * w0.q - wm1.q));
  const Cons d = jst_dissipation(kPaper, 3.0, nu, wm1, w0, wp1, wp2);
  EXPECT_LT((d.q - expected).norm(), 1e-14 * expected.norm());
  const Cons d2 = jst_dissipation(kPaper, 6.0, nu, wm1, w0, wp1, wp2);
  EXPECT_LT((d2 - 2.0 * d).q.norm(), 1e-14 * d.q.norm());
}

TEST(Jst, MirroredStencilGivesExactlyTheOppositeDissipation) {
  std::mt19937 rng(36);
  for (int trial = 0; trial < 200; ++trial) {
    const Cons wm1 = random_cons(rng);
    const Cons w0 = random_cons(rng);
    const Cons wp1 = random_cons(rng);
    const Cons wp2 = random_cons(rng);
    const Cons d = jst_dissipation(kPaper, 1.3, 0.04, wm1, w0, wp1, wp2);
    const Cons m = jst_dissipation(kPaper, 1.3, 0.04, wp2, wp1, w0, wm1);
    EXPECT_EQ(m, -d) << "trial " << trial;
  }
}

TEST(Jst, SecondDifferenceTermDampsAStep) {
  // A step at the face with a strong sensor: d has the sign of the jump, so F_c - d is the
  // central flux minus a positive viscosity times the jump.
  const Cons lo = to_cons(Prim(1.0, Vec3(0.5, 0.0, 0.0), 1.0), kGas);
  const Cons hi = to_cons(Prim(2.0, Vec3(1.5, 0.5, 0.2), 3.0), kGas);
  const Cons d = jst_dissipation(kPaper, 2.0, 0.5, lo, lo, hi, hi);
  for (int v = 0; v < 5; ++v) {
    EXPECT_GT(d[v], 0.0) << "component " << v;
    EXPECT_DOUBLE_EQ(d[v], 2.0 * 0.25 * (hi[v] - lo[v]));
  }
}

TEST(Jst, FourthDifferenceSwitchesOffWhereTheShockTermTakesOver) {
  // w_{i+1} = w_i, so only the 4th-difference term can act.
  std::mt19937 rng(37);
  const Cons wm1 = random_cons(rng);
  const Cons w0 = random_cons(rng);
  const Cons wp2 = random_cons(rng);
  const double nu_switch = kPaper.kappa4 / kPaper.kappa2;  // kappa2 nu = kappa4
  EXPECT_EQ(jst_dissipation(kPaper, 1.0, nu_switch, wm1, w0, w0, wp2), Cons());
  EXPECT_EQ(jst_dissipation(kPaper, 1.0, 2.0 * nu_switch, wm1, w0, w0, wp2), Cons());
  EXPECT_EQ(jst_dissipation(kPaper, 1.0, 1.0, wm1, w0, w0, wp2), Cons());
  const Cons below = jst_dissipation(kPaper, 1.0, 0.5 * nu_switch, wm1, w0, w0, wp2);
  const Cons third = wp2 - 3 * w0 + 3 * w0 - wm1;
  const Cons expected = -(kPaper.kappa4 - kPaper.kappa2 * 0.5 * nu_switch) * third;
  EXPECT_GT(below.q.norm(), 0.0);
  EXPECT_LT((below - expected).q.norm(), 1e-14 * expected.q.norm());
  // Continuous through the switch.
  const Cons just_below = jst_dissipation(kPaper, 1.0, nu_switch * (1 - 1e-9), wm1, w0, w0, wp2);
  EXPECT_LT(just_below.q.norm(), 1e-9 * third.q.norm());
}

TEST(Jst, PressureSensorIsZeroForLinearPressureAndBounded) {
  EXPECT_EQ(jst_pressure_sensor(1.0, 1.5, 2.0), 0.0);
  EXPECT_EQ(jst_pressure_sensor(3.0, 3.0, 3.0), 0.0);
  EXPECT_DOUBLE_EQ(jst_pressure_sensor(1.0, 2.0, 1.0), 2.0 / 6.0);
  EXPECT_GT(jst_pressure_sensor(1.0, 1e-9, 1.0), 1.0 - 1e-8);  // tends to 1 as p_i -> 0
  std::mt19937 rng(38);
  std::uniform_real_distribution<double> log_p(-6.0, 6.0);
  for (int trial = 0; trial < 10000; ++trial) {
    const double a = std::exp(log_p(rng));
    const double b = std::exp(log_p(rng));
    const double c = std::exp(log_p(rng));
    const double nu = jst_pressure_sensor(a, b, c);
    EXPECT_GE(nu, 0.0);
    EXPECT_LE(nu, 1.0);
    EXPECT_EQ(nu, jst_pressure_sensor(c, b, a));                             // symmetric
    EXPECT_NEAR(nu, jst_pressure_sensor(7.0 * a, 7.0 * b, 7.0 * c), 1e-14);  // scale-free
  }
  // A small smooth variation gives a small sensor, O(h^2).
  const auto p = [](double x) { return 1.0 + 0.2 * std::sin(x); };
  const double h = 0.01;
  EXPECT_LT(jst_pressure_sensor(p(1.0 - h), p(1.0), p(1.0 + h)), 0.1 * h * h);
}

TEST(Jst, FaceSensorIsTheLargerCellSensor) {
  EXPECT_EQ(jst_face_sensor(0.1, 0.3), 0.3);
  EXPECT_EQ(jst_face_sensor(0.3, 0.1), 0.3);
  EXPECT_EQ(jst_face_sensor(0.0, 0.0), 0.0);
}

TEST(Jst, MartinelliScalingOfEqualRadiiIsThreeTimesTheRadius) {
  for (double lambda : {0.1, 1.0, 7.5}) {
    EXPECT_DOUBLE_EQ(martinelli_scaled_radius(lambda, lambda, lambda, kMartinelliZeta),
                     3.0 * lambda);
  }
  EXPECT_DOUBLE_EQ(kMartinelliZeta, 2.0 / 3.0);
  // zeta = 0 is isotropic scaling; zeta = 1 the sum of the three radii.
  EXPECT_DOUBLE_EQ(martinelli_scaled_radius(2.0, 5.0, 0.1, 0.0), 6.0);
  EXPECT_DOUBLE_EQ(martinelli_scaled_radius(2.0, 5.0, 0.1, 1.0), 7.1);
}

TEST(Jst, MartinelliScalingMatchesTheRatioForm) {
  std::mt19937 rng(39);
  std::uniform_real_distribution<double> log_l(-4.0, 4.0);
  for (int trial = 0; trial < 1000; ++trial) {
    const double li = std::exp(log_l(rng));
    const double lj = std::exp(log_l(rng));
    const double lk = std::exp(log_l(rng));
    const double z = kMartinelliZeta;
    const double expected = li * (1.0 + std::pow(lj / li, z) + std::pow(lk / li, z));
    EXPECT_NEAR(martinelli_scaled_radius(li, lj, lk, z), expected, 1e-13 * expected);
  }
}

TEST(Jst, MartinelliScalingIsMonotoneAndFiniteOnDegenerateCells) {
  std::mt19937 rng(40);
  std::uniform_real_distribution<double> l(0.0, 10.0);
  const double z = kMartinelliZeta;
  for (int trial = 0; trial < 1000; ++trial) {
    const double li = l(rng);
    const double lj = l(rng);
    const double lk = l(rng);
    const double phi = martinelli_scaled_radius(li, lj, lk, z);
    const double up = 1.0 + 1e-3;
    EXPECT_GT(martinelli_scaled_radius(li * up + 1e-6, lj, lk, z), phi);
    EXPECT_GT(martinelli_scaled_radius(li, lj * up + 1e-6, lk, z), phi);
    EXPECT_GT(martinelli_scaled_radius(li, lj, lk * up + 1e-6, z), phi);
    EXPECT_GE(phi, li);
  }
  // A zero radius in the face direction (a collapsed cell) gives 0, not 0 / 0.
  EXPECT_EQ(martinelli_scaled_radius(0.0, 1.0, 2.0, z), 0.0);
  EXPECT_EQ(martinelli_scaled_radius(0.0, 0.0, 0.0, z), 0.0);
}

TEST(Jst, CubeRootAgreesWithLibmToAFewUlps) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> exponent(-300.0, 300.0);
  for (int n = 0; n < 20000; ++n) {
    const double x = std::pow(10.0, exponent(rng));
    EXPECT_NEAR(cube_root(x), std::cbrt(x), 1e-15 * std::cbrt(x)) << x;  // 4.5 ulps
  }
  for (const double x : {1.0, 8.0, 27.0, 0.125}) EXPECT_NEAR(cube_root(x), std::cbrt(x), 1e-15);
  EXPECT_EQ(cube_root(0.0), 0.0);
  EXPECT_TRUE(std::isnan(cube_root(std::nan(""))));
  EXPECT_EQ(cube_root(INFINITY), INFINITY);
}

// The cube-root form used in the solver is the general one at zeta = 2/3.
TEST(Jst, MartinelliCubeRootFormAgreesWithTheGeneralOne) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> radius(0.0, 50.0);
  for (int n = 0; n < 200; ++n) {
    const Vec3 l(radius(rng), radius(rng), n % 10 == 0 ? 0.0 : radius(rng));
    const Vec3 phi = martinelli_scaled_radii(l);
    const double z = kMartinelliZeta;
    EXPECT_NEAR(phi[0], martinelli_scaled_radius(l[0], l[1], l[2], z), 1e-13 * (1 + phi[0]));
    EXPECT_NEAR(phi[1], martinelli_scaled_radius(l[1], l[0], l[2], z), 1e-13 * (1 + phi[1]));
    EXPECT_NEAR(phi[2], martinelli_scaled_radius(l[2], l[0], l[1], z), 1e-13 * (1 + phi[2]));
  }
}

// The time step scales four cells' radii at once, one in each lane: each cell gets exactly the
// bits it gets alone, whatever its neighbours in the other lanes (zero, infinite or not a number
// included).
TEST(Jst, MartinelliRadiiOfFourCellsAreEachCellsOwn) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> radius(0.0, 50.0);
  const double special[] = {0.0, INFINITY, std::nan(""), 1e-300};
  for (int n = 0; n < 400; ++n) {
    std::array<Vec3, kLanes> cells;
    for (int l = 0; l < kLanes; ++l) {
      const auto pick = [&](int every) {
        return (n + l) % every == 0 ? special[(n + l) % 4] : radius(rng);
      };
      cells[l] = Vec3(pick(5 + l), radius(rng), pick(7));
    }
    Vec3Lanes lambda;
    for (int d = 0; d < 3; ++d) {
      lambda.c[d] = Lanes{cells[0][d], cells[1][d], cells[2][d], cells[3][d]};
    }
    const Vec3Lanes phi = martinelli_scaled_radii(lambda);
    for (int l = 0; l < kLanes; ++l) {
      const Vec3 alone = martinelli_scaled_radii(cells[l]);
      for (int d = 0; d < 3; ++d) {
        EXPECT_EQ(std::bit_cast<std::uint64_t>(phi[d][l]), std::bit_cast<std::uint64_t>(alone[d]))
            << "lane " << l << ", direction " << d;
      }
    }
  }
  const Lanes roots = cube_root(Lanes{27.0, 0.125, 1e-300, 8.0});
  EXPECT_NEAR(roots[0], 3.0, 1e-15);
  EXPECT_NEAR(roots[1], 0.5, 1e-16);
  EXPECT_NEAR(roots[3], 2.0, 1e-15);
}

// The sweep takes the central flux of four faces at once: each face gets exactly the bits of the
// one-face kernel, on fixed and moving faces, whatever the other lanes hold.
TEST(Jst, CentralFluxOfFourFacesIsEachFacesOwn) {
  std::mt19937 rng(38);
  for (int n = 0; n < 400; ++n) {
    std::array<Prim, kLanes> left;
    std::array<Prim, kLanes> right;
    std::array<Vec3, kLanes> areas;
    std::array<double, kLanes> speeds;
    for (int l = 0; l < kLanes; ++l) {
      left[l] = random_prim(rng);
      right[l] = (n + l) % 7 == 0 ? left[l] : random_prim(rng);
      areas[l] = random_vector(rng);
      speeds[l] = (n + l) % 3 == 0 ? 0.0 : 0.4 * areas[l].norm();
    }
    const auto lanes_of = [](const auto& records, int v) {
      Lanes x;
      for (int l = 0; l < kLanes; ++l) x[l] = records[l][v];
      return x;
    };
    const auto state = [&](const std::array<Prim, kLanes>& w) {
      Vec5Lanes q;
      for (int v = 0; v < 5; ++v) q.c[v] = lanes_of(w, v);
      return q;
    };
    const auto rho_E = [&](const std::array<Prim, kLanes>& w) {
      Lanes x;
      for (int l = 0; l < kLanes; ++l) x[l] = to_cons(w[l], kGas).rho_E();
      return x;
    };
    const Vec3Lanes area{{lanes_of(areas, 0), lanes_of(areas, 1), lanes_of(areas, 2)}};
    const Lanes g{speeds[0], speeds[1], speeds[2], speeds[3]};
    const Vec5Lanes f =
        jst_central_flux(rho_E(left), state(left), rho_E(right), state(right), area, g);
    for (int l = 0; l < kLanes; ++l) {
      const Cons alone = jst_central_flux(left[l], right[l], areas[l], speeds[l], kGas);
      for (int v = 0; v < 5; ++v) {
        EXPECT_EQ(std::bit_cast<std::uint64_t>(f[v][l]), std::bit_cast<std::uint64_t>(alone[v]))
            << "lane " << l << ", component " << v;
      }
    }
  }
}

// The sweep takes the dissipation of four faces at once: each face gets exactly the bits of the
// one-face sensors and dissipation, whatever the other lanes hold, with the sensor on and off
// (nu = 1, the coarse levels), strong sensors (eps4 = 0) and a uniform stencil among them.
TEST(Jst, DissipationOfFourFacesIsEachFacesOwn) {
  std::mt19937 rng(37);
  std::uniform_real_distribution<double> radius(0.0, 20.0);
  const auto bits = [](double x) { return std::bit_cast<std::uint64_t>(x); };
  for (int n = 0; n < 400; ++n) {
    std::array<std::array<Prim, 4>, kLanes> stencils;
    std::array<double, kLanes> lambdas;
    for (int l = 0; l < kLanes; ++l) {
      for (Prim& w : stencils[l]) w = random_prim(rng);
      if ((n + l) % 9 == 0) stencils[l].fill(stencils[l][0]);  // uniform: zero dissipation
      if ((n + l) % 5 == 0) stencils[l][2].q[4] *= 40.0;       // a pressure jump: eps4 = 0
      lambdas[l] = radius(rng);
    }
    const auto lanes_of = [&](int m) {
      Vec5Lanes q;
      for (int v = 0; v < 5; ++v) {
        for (int l = 0; l < kLanes; ++l) q.c[v][l] = to_cons(stencils[l][m], kGas)[v];
      }
      return q;
    };
    const auto pressures = [&](int m) {
      Lanes p;
      for (int l = 0; l < kLanes; ++l) p[l] = stencils[l][m].p();
      return p;
    };
    const Lanes sensors =
        jst_face_sensor(jst_pressure_sensor(pressures(0), pressures(1), pressures(2)),
                        jst_pressure_sensor(pressures(1), pressures(2), pressures(3)));
    const bool sensor_on = n % 2 == 0;
    const Lanes nu = sensor_on ? sensors : broadcast(1.0);
    const Lanes lambda{lambdas[0], lambdas[1], lambdas[2], lambdas[3]};
    const Vec5Lanes d =
        jst_dissipation(kPaper, lambda, nu, lanes_of(0), lanes_of(1), lanes_of(2), lanes_of(3));
    for (int l = 0; l < kLanes; ++l) {
      const std::array<Prim, 4>& w = stencils[l];
      const double face_nu =
          sensor_on ? jst_face_sensor(jst_pressure_sensor(w[0].p(), w[1].p(), w[2].p()),
                                      jst_pressure_sensor(w[1].p(), w[2].p(), w[3].p()))
                    : 1.0;
      EXPECT_EQ(bits(nu[l]), bits(face_nu)) << "lane " << l;
      const Cons alone = jst_dissipation(kPaper,
                                         lambdas[l],
                                         face_nu,
                                         to_cons(w[0], kGas),
                                         to_cons(w[1], kGas),
                                         to_cons(w[2], kGas),
                                         to_cons(w[3], kGas));
      for (int v = 0; v < 5; ++v) {
        EXPECT_EQ(bits(d[v][l]), bits(alone[v])) << "lane " << l << ", component " << v;
      }
    }
  }
}

}  // namespace
}  // namespace rollsim::flux
