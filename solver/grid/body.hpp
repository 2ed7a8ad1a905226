// SPDX-License-Identifier: MIT
// The analytic 65 deg sharp-edged delta wing with sting (geometry.md: the NASA NTF / VFE-2
// definition). Lengths in root chords; x from the apex, y to starboard, z up.
#pragma once

namespace rollsim::grid {

// tan(25 deg): the half-span at the trailing edge, b = c_r tan(25 deg).
inline constexpr double kTan25 = 0.46630765815499859;
inline constexpr double kWingHalfSpan = kTan25;
// Half-thickness of the flat part of the section (3.4 % thick plate).
inline constexpr double kPlateHalfThickness = 0.0170008;
// Start of the sting fairing.
inline constexpr double kStingFairingStart = 0.61057;

// Local half-span of the wing at station x (0 outside 0 <= x <= 1).
double wing_half_span(double x);

// Half-thickness of the wing section at (x, y): min(h_le, l, h_te), 0 outside the planform.
double wing_half_thickness(double x, double y);

// Radius of the sting (body of revolution on the x axis) at x; 0 upstream of the fairing.
double sting_radius(double x);

// Height of the upper body surface above z = 0 at (x, y): the union of plate and sting, so
// max(wing_half_thickness, sqrt(r^2 - y^2)); the lower surface is its mirror.
double body_half_height(double x, double y);

}  // namespace rollsim::grid
