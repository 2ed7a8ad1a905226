// SPDX-License-Identifier: MIT
// Anderson acceleration on linear fixed-point iterations whose answer is known: it damps the
// weakly damped oscillating pair that stalls the plain iteration, it is exact in n + 1 steps on
// an n-dimensional map (as GMRES is), it forgets on reset, and its sums give the same bits on
// any number of threads.
#include "time/anderson.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>

namespace rollsim::time {
namespace {

// x <- M x + b with M block diagonal: a rotation by 2 pi / 10 scaled by `slow` (the mode that
// oscillates with a period of 10 iterations), and the rest damped by 0.3 to 0.5.
struct LinearMap {
  Eigen::MatrixXd M;
  Eigen::VectorXd b;
  Eigen::VectorXd fixed_point() const {
    const Eigen::Index n = b.size();
    return (Eigen::MatrixXd::Identity(n, n) - M).partialPivLu().solve(b);
  }
};

LinearMap oscillating_map(int n, double slow) {
  LinearMap map{Eigen::MatrixXd::Zero(n, n), Eigen::VectorXd::LinSpaced(n, 1.0, 2.0)};
  const double angle = 2.0 * std::numbers::pi / 10.0;
  map.M.topLeftCorner(2, 2) << slow * std::cos(angle), -slow * std::sin(angle),
      slow * std::sin(angle), slow * std::cos(angle);
  for (int i = 2; i < n; ++i) map.M(i, i) = 0.3 + 0.2 * i / n;
  // A rotation of the basis couples the modes in every component.
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Random(n, n).householderQr().householderQ();
  map.M = Q * map.M * Q.transpose();
  return map;
}

// Iterations until the error is below `tolerance` times the first one (or `limit`).
int iterations_to(const LinearMap& map,
                  AndersonMixing* anderson,
                  double tolerance,
                  int limit,
                  Eigen::VectorXd* last = nullptr) {
  const Eigen::VectorXd exact = map.fixed_point();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(map.b.size());
  const double first = (x - exact).norm();
  int k = 0;
  while (k < limit && (x - exact).norm() > tolerance * first) {
    Eigen::VectorXd g = map.M * x + map.b;
    if (anderson) anderson->mix(x, g);
    x = g;
    ++k;
  }
  if (last) *last = x;
  return k;
}

TEST(Anderson, DampsTheWeaklyDampedOscillationThatStallsThePlainIteration) {
  const LinearMap map = oscillating_map(40, 0.97);
  const int plain = iterations_to(map, nullptr, 1e-8, 2000);
  AndersonMixing anderson(6);
  Eigen::VectorXd x;
  const int accelerated = iterations_to(map, &anderson, 1e-8, 2000, &x);
  EXPECT_GT(plain, 500);  // 0.97 per iteration: about 600 iterations for 8 orders
  EXPECT_LT(accelerated, plain / 10);
  EXPECT_LT((x - map.fixed_point()).norm(), 1e-8 * map.fixed_point().norm());
  RecordProperty(
      "iterations",
      std::to_string(plain) + " plain, " + std::to_string(accelerated) + " with depth 6");
}

// With a depth of at least the dimension, the iterates are GMRES's: the fixed point of an
// n-dimensional affine map comes after n + 1 mixes, up to round-off.
TEST(Anderson, IsExactAfterOneMoreStepThanTheDimensionOnALinearMap) {
  const int n = 4;
  const LinearMap map = oscillating_map(n, 0.99);
  AndersonMixing anderson(n);
  Eigen::VectorXd x;
  const int k = iterations_to(map, &anderson, 1e-10, n + 2, &x);
  EXPECT_LE(k, n + 2);
  EXPECT_LT((x - map.fixed_point()).norm(), 1e-10 * map.fixed_point().norm());
}

TEST(Anderson, FirstMixAfterAResetIsThePlainImage) {
  const LinearMap map = oscillating_map(8, 0.9);
  AndersonMixing anderson(3);
  iterations_to(map, &anderson, 1e-3, 5);
  EXPECT_GT(anderson.coefficients().size(), 0);
  anderson.reset();
  const Eigen::VectorXd x = Eigen::VectorXd::Constant(8, 0.25);
  const Eigen::VectorXd image = map.M * x + map.b;
  Eigen::VectorXd g = image;
  anderson.mix(x, g);
  EXPECT_EQ(g, image);
  EXPECT_EQ(anderson.coefficients().size(), 0);
}

TEST(Anderson, GivesTheSameBitsOnOneAndOnTwoThreads) {
  const Eigen::Index n = 100003;  // several chunks and a remainder, past the threading threshold
  const auto run = [&](int threads) {
    omp_set_num_threads(threads);
    AndersonMixing anderson(3);
    Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(n, 0.0, 1.0);
    for (int k = 0; k < 6; ++k) {
      // A nonlinear map, so that no two differences are parallel.
      Eigen::VectorXd g = (0.9 * x.array().sin() + 0.05 * x.array().square() + 0.1).matrix();
      anderson.mix(x, g);
      x = g;
    }
    return x;
  };
  const Eigen::VectorXd one = run(1);
  const Eigen::VectorXd two = run(2);
  omp_set_num_threads(2);
  ASSERT_EQ(one.size(), two.size());
  EXPECT_EQ(std::memcmp(one.data(), two.data(), sizeof(double) * one.size()), 0);
}

TEST(Anderson, RefusesADepthBelowOne) { EXPECT_THROW(AndersonMixing(0), std::invalid_argument); }

}  // namespace
}  // namespace rollsim::time
