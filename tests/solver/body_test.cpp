// SPDX-License-Identifier: MIT
#include "grid/body.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace rollsim::grid {
namespace {

TEST(Body, HalfSpanIsTan25) {
  EXPECT_DOUBLE_EQ(kWingHalfSpan, std::tan(25.0 * std::numbers::pi / 180.0));
  EXPECT_DOUBLE_EQ(wing_half_span(1.0), kWingHalfSpan);
  EXPECT_DOUBLE_EQ(wing_half_span(0.5), 0.5 * kWingHalfSpan);
  EXPECT_EQ(wing_half_span(1.2), 0.0);
}

TEST(Body, SectionIsSharpAtBothEdgesAndFlatInBetween) {
  EXPECT_EQ(wing_half_thickness(0.5, 0.5 * kWingHalfSpan), 0.0);  // leading edge
  EXPECT_NEAR(wing_half_thickness(1.0, 0.1), 0.0, 1e-15);         // trailing edge
  EXPECT_DOUBLE_EQ(wing_half_thickness(0.5, 0.0), kPlateHalfThickness);
  // The edge regions reach the plate thickness with zero slope where they end.
  EXPECT_NEAR(wing_half_thickness(0.9, 0.1), kPlateHalfThickness, 1e-12);
  const double x_end_of_le = 0.3 / kTan25 + 0.15;
  EXPECT_NEAR(wing_half_thickness(x_end_of_le, 0.3), kPlateHalfThickness, 1e-9);
  // Half-way through the leading-edge region: x1 d (3/2 - 3/4 + 1/8).
  EXPECT_NEAR(wing_half_thickness(0.3 / kTan25 + 0.075, 0.3), 0.15 * 0.1133386669 * 0.875, 1e-12);
  EXPECT_EQ(wing_half_thickness(0.5, 0.3), 0.0);  // outside the planform
}

TEST(Body, StingRadiiAtTheDefiningStations) {
  EXPECT_EQ(sting_radius(0.6), 0.0);
  EXPECT_NEAR(sting_radius(0.97974), 0.064119, 2e-6);  // fairing end meets the cylinder
  EXPECT_DOUBLE_EQ(sting_radius(1.0), 0.064119);
  EXPECT_DOUBLE_EQ(sting_radius(1.175), 0.064119);
  EXPECT_DOUBLE_EQ(sting_radius(1.253), 0.06564);
  EXPECT_DOUBLE_EQ(sting_radius(1.684), 0.08258);
  EXPECT_DOUBLE_EQ(sting_radius(5.0), 0.08258);
  EXPECT_NEAR(sting_radius(0.5 * (1.253 + 1.684)), 0.5 * (0.06564 + 0.08258), 1e-12);
  // The fairing grows monotonically and emerges from the wing just behind 61 % chord.
  for (double x = 0.62; x < 0.979; x += 0.01) EXPECT_LT(sting_radius(x), sting_radius(x + 0.01));
  EXPECT_LT(sting_radius(0.63), kPlateHalfThickness);
  EXPECT_GT(sting_radius(0.64), kPlateHalfThickness);
}

TEST(Body, BodyHeightIsTheUnionOfPlateAndSting) {
  EXPECT_DOUBLE_EQ(body_half_height(0.95, 0.0), sting_radius(0.95));
  EXPECT_DOUBLE_EQ(body_half_height(0.95, 0.2), wing_half_thickness(0.95, 0.2));
  EXPECT_DOUBLE_EQ(body_half_height(1.5, 0.0), sting_radius(1.5));
  EXPECT_EQ(body_half_height(1.5, 0.2), 0.0);  // the wake cut
  EXPECT_DOUBLE_EQ(body_half_height(0.95, -0.2), body_half_height(0.95, 0.2));
}

}  // namespace
}  // namespace rollsim::grid
