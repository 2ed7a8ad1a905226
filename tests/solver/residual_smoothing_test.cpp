// SPDX-License-Identifier: MIT
// Implicit residual smoothing: each line solve satisfies its tridiagonal (or cyclic) system.
#include "time/residual_smoothing.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "random_states.hpp"

namespace rollsim::time {
namespace {

Cons random_cons(std::mt19937& rng) { return to_cons(testing::random_prim(rng), Gas{}); }

// (1 + 2 eps) x_t - eps (x_{t-1} + x_{t+1}), with zero beyond the ends or wrapped.
Vec5 apply_operator(const std::vector<Cons>& x, int t, double eps, bool cyclic) {
  const int n = static_cast<int>(x.size());
  const auto value = [&](int s) -> Vec5 {
    if (cyclic) return x[(s + n) % n].q;
    return s < 0 || s >= n ? Vec5(Vec5::Zero()) : x[s].q;
  };
  return (1.0 + 2.0 * eps) * value(t) - eps * (value(t - 1) + value(t + 1));
}

void expect_solves(int n, double eps, bool cyclic) {
  std::mt19937 rng(n);
  std::vector<Cons> rhs(n);
  for (auto& r : rhs) r = random_cons(rng);
  std::vector<Cons> x = rhs;
  LineSolver(n, eps, cyclic).solve(x.data(), 1, 1);
  for (int t = 0; t < n; ++t) {
    EXPECT_LT((apply_operator(x, t, eps, cyclic && n > 2) - rhs[t].q).norm(), 1e-12)
        << "n " << n << " eps " << eps << " cyclic " << cyclic << " row " << t;
  }
}

TEST(LineSolver, SolvesOpenLines) {
  for (int n : {1, 2, 3, 8, 71}) expect_solves(n, 0.7, false);
}

TEST(LineSolver, SolvesCyclicLines) {
  for (int n : {3, 4, 16, 128}) expect_solves(n, 1.3, true);
}

// Strided solves of several lines at once give the same as one line at a time.
TEST(LineSolver, SolvesStridedLinesLikeSingleOnes) {
  const int n = 9;
  const int width = 4;
  std::mt19937 rng(3);
  std::vector<Cons> block(n * width);
  for (auto& r : block) r = random_cons(rng);
  std::vector<Cons> together = block;
  const LineSolver solver(n, 0.5, true);
  solver.solve(together.data(), width, width);
  for (int w = 0; w < width; ++w) {
    std::vector<Cons> line(n);
    for (int t = 0; t < n; ++t) line[t] = block[t * width + w];
    solver.solve(line.data(), 1, 1);
    for (int t = 0; t < n; ++t) EXPECT_EQ(line[t], together[t * width + w]);
  }
}

}  // namespace
}  // namespace rollsim::time
