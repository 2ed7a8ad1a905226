// SPDX-License-Identifier: MIT
#include "grid/stretching.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace rollsim::grid {
namespace {

void expect_increasing_unit_interval(const std::vector<double>& s, int cells) {
  ASSERT_EQ(s.size(), static_cast<std::size_t>(cells + 1));
  EXPECT_EQ(s.front(), 0.0);
  EXPECT_EQ(s.back(), 1.0);
  for (int n = 0; n < cells; ++n) EXPECT_LT(s[n], s[n + 1]) << "at " << n;
}

TEST(Stretching, TwoSidedMeetsBothEndSpacings) {
  for (auto [first, last] :
       {std::pair{0.002, 0.01}, std::pair{0.01, 0.002}, std::pair{0.02, 0.03}}) {
    const int cells = 48;
    const auto s = two_sided_stretching(cells, first, last);
    expect_increasing_unit_interval(s, cells);
    EXPECT_NEAR(s[1] - s[0], first, 0.15 * first);
    EXPECT_NEAR(s[cells] - s[cells - 1], last, 0.15 * last);
  }
}

TEST(Stretching, TwoSidedWithCoarseEndsUsesTheTangentBranch) {
  const int cells = 20;
  const auto s = two_sided_stretching(cells, 0.08, 0.08);  // coarser than uniform at the ends
  expect_increasing_unit_interval(s, cells);
  EXPECT_GT(s[1] - s[0], s[cells / 2 + 1] - s[cells / 2]);
}

TEST(Stretching, OneSidedMeetsFirstSpacingAndGrowsMonotonically) {
  const int cells = 32;
  const auto s = one_sided_stretching(cells, 0.0007);
  expect_increasing_unit_interval(s, cells);
  EXPECT_NEAR(s[1], 0.0007, 0.15 * 0.0007);
  for (int n = 1; n < cells; ++n) EXPECT_GT(s[n + 1] - s[n], s[n] - s[n - 1]);
}

TEST(Stretching, UniformSpacingGivesUniformPoints) {
  const auto s = one_sided_stretching(10, 0.1);
  for (int n = 0; n <= 10; ++n) EXPECT_NEAR(s[n], 0.1 * n, 1e-12);
}

TEST(Stretching, RejectsSpacingOutsideTheInterval) {
  EXPECT_THROW(one_sided_stretching(10, 0.0), std::invalid_argument);
  EXPECT_THROW(two_sided_stretching(10, 0.1, 1.5), std::invalid_argument);
  EXPECT_THROW(two_sided_stretching(0, 0.1, 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace rollsim::grid
