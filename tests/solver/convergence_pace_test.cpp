// SPDX-License-Identifier: MIT
#include "flow/convergence_pace.hpp"

#include <gtest/gtest.h>

namespace rollsim::flow {
namespace {

// One second a cycle; 0.03 orders a cycle for the first 100 cycles, then 0.001: the way a
// multigrid residual falls fast and then slowly.
ConvergencePace fast_then_slow(int cycles) {
  ConvergencePace pace;
  double drop = 0.0;
  for (int c = 1; c <= cycles; ++c) {
    drop += c <= 100 ? 0.03 : 0.001;
    pace.add(c, drop);
  }
  return pace;
}

TEST(ConvergencePace, TakesTheRecentRateNotTheMeanSinceTheStart) {
  // At cycle 400 the drop is 3.3; 2.7 orders more at 0.001 a cycle take 2700 s. The mean rate
  // since the start (3.3 orders in 400 s) would promise 327 s.
  const ConvergencePace pace = fast_then_slow(400);
  EXPECT_NEAR(pace.seconds_left(6.0, 10000), 2700.0, 1e-6);
}

TEST(ConvergencePace, IsCappedByTheCyclesLeftAndEndsAtTheTarget) {
  const ConvergencePace pace = fast_then_slow(400);
  EXPECT_DOUBLE_EQ(pace.seconds_left(6.0, 100), 100.0);  // 100 cycles at 1 s each
  EXPECT_EQ(pace.seconds_left(3.0, 100), 0.0);           // already reached
  ConvergencePace stalled;
  for (int c = 1; c <= 50; ++c) stalled.add(c, 1.0);
  EXPECT_DOUBLE_EQ(stalled.seconds_left(6.0, 20), 20.0);  // no progress: the cycle budget
  EXPECT_EQ(ConvergencePace().seconds_left(6.0, 20), 0.0);
}

}  // namespace
}  // namespace rollsim::flow
