// SPDX-License-Identifier: MIT
#include "core/state.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "random_states.hpp"

namespace rollsim {
namespace {

using rollsim::testing::random_prim;
using rollsim::testing::random_vector;

TEST(State, NamedAccessorsReadTheirComponents) {
  const Prim w(1.2, Vec3(0.3, -0.4, 0.5), 2.5);
  EXPECT_EQ(w.rho(), 1.2);
  EXPECT_EQ(w.u(), 0.3);
  EXPECT_EQ(w.v(), -0.4);
  EXPECT_EQ(w.w(), 0.5);
  EXPECT_EQ(w.velocity(), Vec3(0.3, -0.4, 0.5));
  EXPECT_EQ(w.p(), 2.5);
  const Cons u(2.0, Vec3(1.0, 2.0, 3.0), 8.0);
  EXPECT_EQ(u.rho(), 2.0);
  EXPECT_EQ(u.momentum(), Vec3(1.0, 2.0, 3.0));
  EXPECT_EQ(u.velocity(), Vec3(0.5, 1.0, 1.5));
  EXPECT_EQ(u.rho_E(), 8.0);
  EXPECT_EQ(u.E(), 4.0);
}

TEST(State, ArithmeticActsComponentwise) {
  const Cons a(1.0, Vec3(2.0, 3.0, 4.0), 5.0);
  const Cons b(0.5, Vec3(-1.0, 1.0, 2.0), 1.0);
  EXPECT_EQ(a + b, Cons(1.5, Vec3(1.0, 4.0, 6.0), 6.0));
  EXPECT_EQ(a - b, Cons(0.5, Vec3(3.0, 2.0, 2.0), 4.0));
  EXPECT_EQ(2 * a - a * 2.0, Cons());
  EXPECT_EQ(-a + a, Cons());
}

TEST(State, PrimitiveToConservativeRoundTrip) {
  std::mt19937 rng(1);
  const Gas gas;
  for (int trial = 0; trial < 1000; ++trial) {
    const Prim w = random_prim(rng);
    const Prim back = to_prim(to_cons(w, gas), gas);
    for (int v = 0; v < 5; ++v) {
      EXPECT_NEAR(back[v], w[v], 1e-14 * (1.0 + std::abs(w[v]))) << "trial " << trial;
    }
  }
}

TEST(State, ConservativeValuesOfAKnownState) {
  const Gas gas{1.4};
  const Prim w(2.0, Vec3(1.0, 0.0, -1.0), 1.4);
  const Cons u = to_cons(w, gas);
  EXPECT_DOUBLE_EQ(u.rho(), 2.0);
  EXPECT_EQ(u.momentum(), Vec3(2.0, 0.0, -2.0));
  EXPECT_DOUBLE_EQ(u.rho_E(), 1.4 / 0.4 + 0.5 * 2.0 * 2.0);
  EXPECT_DOUBLE_EQ(sound_speed(w, gas), std::sqrt(1.4 * 1.4 / 2.0));
  EXPECT_DOUBLE_EQ(total_enthalpy(w, gas), (u.rho_E() + w.p()) / w.rho());
}

TEST(State, FluxOfAStateAtRestIsPressureTimesArea) {
  std::mt19937 rng(2);
  const Gas gas;
  for (int trial = 0; trial < 100; ++trial) {
    const Prim rest(random_prim(rng).rho(), Vec3::Zero(), 1.0 + trial * 0.01);
    const Vec3 S = random_vector(rng);
    const Cons f = euler_flux(rest, S, 0.0, gas);
    EXPECT_EQ(f.rho(), 0.0);
    EXPECT_EQ(f.momentum(), rest.p() * S);
    EXPECT_EQ(f.rho_E(), 0.0);
  }
}

TEST(State, FluxIsLinearInTheAreaVector) {
  std::mt19937 rng(3);
  const Gas gas;
  for (int trial = 0; trial < 100; ++trial) {
    const Prim w = random_prim(rng);
    const Vec3 S1 = random_vector(rng);
    const Vec3 S2 = random_vector(rng);
    const double a = 0.7;
    const double b = -1.9;
    const double g1 = 0.3;  // x_t . S is linear in S too
    const double g2 = -0.8;
    const Cons lhs = euler_flux(w, a * S1 + b * S2, a * g1 + b * g2, gas);
    const Cons rhs = a * euler_flux(w, S1, g1, gas) + b * euler_flux(w, S2, g2, gas);
    EXPECT_LT((lhs - rhs).q.norm(), 1e-13 * (1.0 + rhs.q.norm())) << "trial " << trial;
  }
}

TEST(State, FluxMatchesTheDefinitionFDotSMinusGridSpeedTimesU) {
  const Gas gas;
  const Prim w(1.3, Vec3(0.4, -0.2, 0.9), 0.8);
  const Vec3 S(0.2, -1.1, 0.5);
  const double g = 0.37;
  const Cons u = to_cons(w, gas);
  const double H = total_enthalpy(w, gas);
  // F . S = (rho V, rho u V + p S, rho H V), V = u . S.
  const double V = w.velocity().dot(S);
  const Cons fs(w.rho() * V, w.rho() * V * w.velocity() + w.p() * S, w.rho() * H * V);
  const Cons expected = fs - g * u;
  EXPECT_LT((euler_flux(w, S, g, gas) - expected).q.norm(), 1e-14);
}

TEST(State, FaceMovingWithTheFlowCarriesOnlyPressure) {
  std::mt19937 rng(4);
  const Gas gas;
  for (int trial = 0; trial < 100; ++trial) {
    const Prim w = random_prim(rng);
    const Vec3 S = random_vector(rng);
    const double V = w.velocity().dot(S);
    const Cons f = euler_flux(w, S, V, gas);
    EXPECT_EQ(f.rho(), 0.0);
    EXPECT_EQ(f.momentum(), w.p() * S);
    EXPECT_EQ(f.rho_E(), w.p() * V);
  }
}

TEST(State, FluxDifferentialIsTheDerivativeOfTheFluxAlongTheIncrement) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> component(-1.0, 1.0);
  const Gas gas;
  for (int trial = 0; trial < 100; ++trial) {
    const Prim w = random_prim(rng);
    const Cons u = to_cons(w, gas);
    const Vec3 S = random_vector(rng);
    const double g = component(rng);
    Vec5 du;
    for (int v = 0; v < 5; ++v) du[v] = 0.1 * component(rng) * u.q.cwiseAbs().maxCoeff();
    // Central differences of the flux, exact for a quadratic, leave O(h^2).
    const double h = 1e-5;
    const Vec5 difference = (euler_flux(to_prim(Cons(Vec5(u.q + h * du)), gas), S, g, gas).q -
                             euler_flux(to_prim(Cons(Vec5(u.q - h * du)), gas), S, g, gas).q) /
                            (2.0 * h);
    const Vec5 differential = euler_flux_differential(u, w, du, S, g, gas);
    EXPECT_LT((differential - difference).norm(), 1e-7 * (1.0 + difference.norm())) << trial;
  }
}

TEST(State, FluxDifferentialOfTheStateItselfIsTheFlux) {
  // The flux is homogeneous of degree one in U (Euler's theorem): A(U) U = F(U).
  std::mt19937 rng(6);
  const Gas gas;
  for (int trial = 0; trial < 100; ++trial) {
    const Prim w = random_prim(rng);
    const Cons u = to_cons(w, gas);
    const Vec3 S = random_vector(rng);
    const Vec5 flux = euler_flux(w, S, 0.3, gas).q;
    EXPECT_LT((euler_flux_differential(u, w, u.q, S, 0.3, gas) - flux).norm(), 1e-12 * flux.norm())
        << trial;
  }
}

TEST(State, SpectralRadiusUsesTheRelativeNormalVelocity) {
  const Gas gas;
  const Prim w(1.0, Vec3(2.0, 0.0, 0.0), 1.0 / 1.4);  // c = 1
  EXPECT_DOUBLE_EQ(spectral_radius(w, Vec3(3.0, 0.0, 0.0), 0.0, gas), 6.0 + 3.0);
  EXPECT_DOUBLE_EQ(spectral_radius(w, Vec3(3.0, 0.0, 0.0), 6.0, gas), 3.0);
  EXPECT_DOUBLE_EQ(spectral_radius(w, Vec3(0.0, 2.0, 0.0), 0.0, gas), 2.0);
}

TEST(State, GasValidateRejectsGammaOutOfRange) {
  EXPECT_NO_THROW(validate(Gas{}));
  EXPECT_THROW(validate(Gas{1.0}), std::invalid_argument);
  EXPECT_THROW(validate(Gas{std::nan("")}), std::invalid_argument);
  try {
    validate(Gas{0.9});
    FAIL() << "gamma 0.9 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gas.gamma"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rollsim
