// SPDX-License-Identifier: MIT
#include "flux/muscl.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "random_states.hpp"

namespace rollsim::flux {
namespace {

using rollsim::testing::random_prim;

// Cell values w_i = a + b i, variable by variable, with mixed signs and a zero slope.
Prim linear(double i) {
  return Prim(Vec5(1.0 + 0.25 * i, -0.5 - 0.125 * i, 0.3, 2.0 + 1e-3 * i, 0.7 - 0.05 * i));
}

TEST(Muscl, LinearDataIsReconstructedExactly) {
  for (double kappa : {-1.0, 0.0, 1.0 / 3.0, 1.0}) {
    const MusclCoeffs c{1e-12, kappa};
    for (int i = -3; i <= 3; ++i) {
      const auto [left, right] =
          muscl_face_states(linear(i - 1), linear(i), linear(i + 1), linear(i + 2), c);
      const Prim face = linear(i + 0.5);
      for (int v = 0; v < 5; ++v) {
        EXPECT_NEAR(left[v], face[v], 1e-15 * (1.0 + std::abs(face[v]))) << "kappa " << kappa;
        EXPECT_NEAR(right[v], face[v], 1e-15 * (1.0 + std::abs(face[v]))) << "kappa " << kappa;
      }
    }
  }
}

// Next to a plateau s = eps / (D^2 + eps) instead of 0, so a face state can move off the
// plateau's value by about eps / D: 1e-13 for this step of 3.
TEST(Muscl, StepIsNotSmearedOrOvershot) {
  const MusclCoeffs c;
  const Prim lo(Vec5::Constant(1.0));
  const Prim hi(Vec5::Constant(4.0));
  const auto expect_near = [](const Prim& got, const Prim& want) {
    EXPECT_LE((got.q - want.q).cwiseAbs().maxCoeff(), 1e-12) << got.q.transpose();
  };
  // Step at the face: each side keeps its own value.
  auto [left, right] = muscl_face_states(lo, lo, hi, hi, c);
  expect_near(left, lo);
  expect_near(right, hi);
  // Step one face downstream or upstream: both face states are the plateau's value.
  std::tie(left, right) = muscl_face_states(lo, lo, lo, hi, c);
  expect_near(left, lo);
  expect_near(right, lo);
  std::tie(left, right) = muscl_face_states(lo, hi, hi, hi, c);
  expect_near(left, hi);
  expect_near(right, hi);
}

TEST(Muscl, FaceStatesStayBetweenTheTwoCellValues) {
  // For any stencil, each face state lies between w_i and w_{i+1}: no new extrema.
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  for (double kappa : {-1.0, 0.0, 1.0 / 3.0, 1.0}) {
    const MusclCoeffs c{1e-12, kappa};
    for (int trial = 0; trial < 20000; ++trial) {
      Prim w[4];
      for (Prim& x : w) {
        for (int v = 0; v < 5; ++v) x[v] = d(rng);
      }
      const auto [left, right] = muscl_face_states(w[0], w[1], w[2], w[3], c);
      for (int v = 0; v < 5; ++v) {
        const double lo = std::min(w[1][v], w[2][v]);
        const double hi = std::max(w[1][v], w[2][v]);
        EXPECT_GE(left[v], lo);
        EXPECT_LE(left[v], hi);
        EXPECT_GE(right[v], lo);
        EXPECT_LE(right[v], hi);
      }
    }
  }
}

TEST(Muscl, LocalExtremumIsReconstructedFirstOrder) {
  const MusclCoeffs c;
  const Prim a(Vec5::Constant(1.0));
  const Prim peak(Vec5::Constant(2.0));
  const Prim b(Vec5::Constant(1.5));
  const Prim e(Vec5::Constant(0.5));
  // Maximum in the left cell, minimum in the right one.
  auto [left, right] = muscl_face_states(a, peak, e, b, c);
  EXPECT_EQ(left, peak);
  EXPECT_EQ(right, e);
  // A smooth maximum (quadratic data) is clipped too.
  const auto q = [](double x) { return Prim(Vec5::Constant(1.0 - x * x)); };
  std::tie(left, right) = muscl_face_states(q(-1), q(0), q(1), q(2), c);
  EXPECT_EQ(left, q(0));
  EXPECT_NE(right, q(1));  // monotone on the right cell's side: limited but not first order
}

TEST(Muscl, MirroringTheStencilSwapsTheFaceStatesExactly) {
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> d(-2.0, 2.0);
  const MusclCoeffs c;
  for (int trial = 0; trial < 5000; ++trial) {
    Prim w[4];
    for (Prim& x : w) {
      for (int v = 0; v < 5; ++v) x[v] = d(rng);
    }
    const auto [left, right] = muscl_face_states(w[0], w[1], w[2], w[3], c);
    const auto [left_m, right_m] = muscl_face_states(w[3], w[2], w[1], w[0], c);
    EXPECT_EQ(left_m, right);
    EXPECT_EQ(right_m, left);
  }
}

TEST(Muscl, IncrementIsOddAndVanAlbadaIsBounded) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> d(-3.0, 3.0);
  const MusclCoeffs c;
  for (int trial = 0; trial < 5000; ++trial) {
    const double a = d(rng);
    const double b = d(rng);
    EXPECT_EQ(muscl_increment(-a, -b, c), -muscl_increment(a, b, c));
    const double s = van_albada(a, b, c.epsilon);
    EXPECT_GE(s, 0.0);
    EXPECT_LE(s, 1.0);
  }
  EXPECT_EQ(van_albada(0.3, 0.3, 0.0), 1.0);
  EXPECT_EQ(van_albada(0.3, -0.3, 1e-12), 0.0);
  EXPECT_EQ(van_albada(0.0, 0.0, 0.0), 0.0);  // no 0 / 0
}

// s has no jump where D- D+ changes sign: a round-off change of a vanishing difference moves it
// by a round-off amount, not by up to 1/2.
TEST(Muscl, VanAlbadaIsContinuousWhereADifferenceVanishes) {
  const double eps = MusclCoeffs{}.epsilon;
  const double d = std::sqrt(eps);  // where a cut at D- D+ = 0 would jump by 1/2
  for (const double tiny : {1e-300, 1e-20, 1e-16}) {
    EXPECT_NEAR(van_albada(tiny, d, eps), van_albada(-tiny, d, eps), 1e-9) << tiny;
    EXPECT_NEAR(van_albada(d, tiny, eps), van_albada(d, -tiny, eps), 1e-9) << tiny;
  }
  EXPECT_NEAR(van_albada(0.0, d, eps), 0.5, 1e-12);
}

// Face-value errors of a reconstructed sine: the cell averages of sin(2 pi x) on n periodic
// cells, against the exact value at each face; `away` keeps only faces farther than 0.1 from
// the extrema x = 1/4, 3/4 (where the limiter clips to first order).
struct SineErrors {
  double max_away = 0.0;  // max over faces away from the extrema, both face states
  double l1 = 0.0;        // h sum over all faces, both face states
};

SineErrors sine_errors(int n, const MusclCoeffs& c) {
  const double h = 1.0 / n;
  const double k = 2.0 * std::numbers::pi;
  std::vector<Prim> w(n);
  for (int i = 0; i < n; ++i) {
    const double mean = (std::cos(k * i * h) - std::cos(k * (i + 1) * h)) / (k * h);
    w[i] = Prim(Vec5::Constant(mean));
  }
  const auto cell = [&](int i) { return w[(i % n + n) % n]; };
  SineErrors e;
  for (int i = 0; i < n; ++i) {
    const double x = (i + 1) * h;  // face between cells i and i+1
    const double exact = std::sin(k * x);
    const auto [left, right] = muscl_face_states(cell(i - 1), cell(i), cell(i + 1), cell(i + 2), c);
    const double err = std::max(std::abs(left[0] - exact), std::abs(right[0] - exact));
    e.l1 += h * (std::abs(left[0] - exact) + std::abs(right[0] - exact));
    const double xf = x - std::floor(x);
    if (std::abs(xf - 0.25) > 0.1 && std::abs(xf - 0.75) > 0.1) {
      e.max_away = std::max(e.max_away, err);
    }
  }
  return e;
}

TEST(Muscl, SmoothDataIsReconstructedAtLeastSecondOrder) {
  const MusclCoeffs c;
  const SineErrors e20 = sine_errors(20, c);
  const SineErrors e40 = sine_errors(40, c);
  const SineErrors e80 = sine_errors(80, c);
  const double order_away_1 = std::log2(e20.max_away / e40.max_away);
  const double order_away_2 = std::log2(e40.max_away / e80.max_away);
  const double order_l1_1 = std::log2(e20.l1 / e40.l1);
  const double order_l1_2 = std::log2(e40.l1 / e80.l1);
  EXPECT_GE(order_away_1, 1.8);
  EXPECT_GE(order_away_2, 1.8);
  EXPECT_GE(order_l1_1, 1.8);
  EXPECT_GE(order_l1_2, 1.8);
  RecordProperty("order_max_away_20_40", std::to_string(order_away_1));
  RecordProperty("order_max_away_40_80", std::to_string(order_away_2));
  RecordProperty("order_l1_20_40", std::to_string(order_l1_1));
  RecordProperty("order_l1_40_80", std::to_string(order_l1_2));
  std::printf("MUSCL sine orders: max away from extrema %.2f %.2f, L1 %.2f %.2f\n",
              order_away_1,
              order_away_2,
              order_l1_1,
              order_l1_2);
}

TEST(Muscl, ValidateRejectsOutOfRangeCoefficientsNamingTheField) {
  EXPECT_NO_THROW(validate(MusclCoeffs{}));
  const auto message = [](const MusclCoeffs& c) {
    try {
      validate(c);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(MusclCoeffs{-1.0, 1.0 / 3.0}).find("numerics.muscl.epsilon"),
            std::string::npos);
  EXPECT_NE(message(MusclCoeffs{1e-12, 1.5}).find("numerics.muscl.kappa"), std::string::npos);
  EXPECT_NE(message(MusclCoeffs{1e-12, std::nan("")}).find("numerics.muscl.kappa"),
            std::string::npos);
}

// The sweep reconstructs four faces at once: each lane gets exactly the one-face kernel's bits,
// whatever the other lanes hold, for every kappa and with eps = 0, at extrema (s = 0), on uniform
// stencils (with eps = 0 van Albada's denominator is zero) and on smooth and random data.
TEST(Muscl, FaceStatesOfFourFacesAreEachFacesOwn) {
  std::mt19937 rng(41);
  const std::array<MusclCoeffs, 4> coeffs{
      MusclCoeffs{}, MusclCoeffs{0.0, 1.0 / 3.0}, MusclCoeffs{1e-12, -1.0}, MusclCoeffs{0.0, 1.0}};
  const auto bits = [](double x) { return std::bit_cast<std::uint64_t>(x); };
  int extrema = 0;
  int no_differences = 0;
  for (int n = 0; n < 400; ++n) {
    const MusclCoeffs& c = coeffs[n % coeffs.size()];
    std::array<std::array<Prim, 4>, kLanes> stencils;
    for (int l = 0; l < kLanes; ++l) {
      std::array<Prim, 4>& w = stencils[l];
      for (Prim& cell : w) cell = random_prim(rng);
      if ((n + l) % 5 == 0) {  // smooth: linear in every variable
        for (int m = 2; m < 4; ++m) w[m].q = w[1].q + (m - 1) * (w[1].q - w[0].q);
      }
      if ((n + l) % 7 == 0) w.fill(w[0]);      // uniform
      if ((n + l) % 11 == 0) w[2].q = w[0].q;  // an extremum at each of the face's cells
    }
    const auto lanes_of = [&](int m) {
      Vec5Lanes q{};
      for (int v = 0; v < 5; ++v) {
        for (int l = 0; l < kLanes; ++l) q.c[v][l] = stencils[l][m][v];
      }
      return q;
    };
    const FaceStateLanes face =
        muscl_face_states(lanes_of(0), lanes_of(1), lanes_of(2), lanes_of(3), c);
    for (int l = 0; l < kLanes; ++l) {
      const std::array<Prim, 4>& w = stencils[l];
      const auto [left, right] = muscl_face_states(w[0], w[1], w[2], w[3], c);
      for (int v = 0; v < 5; ++v) {
        EXPECT_EQ(bits(face.left[v][l]), bits(left[v])) << "lane " << l << ", component " << v;
        EXPECT_EQ(bits(face.right[v][l]), bits(right[v])) << "lane " << l << ", component " << v;
        const double d_minus = w[1][v] - w[0][v];
        const double d_plus = w[2][v] - w[1][v];
        if (d_minus * d_minus + d_plus * d_plus + c.epsilon == 0.0) {
          ++no_differences;
        } else if (van_albada(d_minus, d_plus, c.epsilon) == 0.0) {
          ++extrema;
        }
      }
    }
  }
  EXPECT_GT(extrema, 100);
  EXPECT_GT(no_differences, 100);
}

}  // namespace
}  // namespace rollsim::flux
