// SPDX-License-Identifier: MIT
// MUSCL reconstruction of the primitive variables at a face, variable by variable, with the
// kappa-scheme limited by van Albada's smooth limiter in the form of Anderson, Thomas and
// van Leer (AIAA J. 24, 1986). For the face i+1/2 between cells i and i+1, with
// D- = w_i - w_{i-1} and D+ = w_{i+1} - w_i,
//
//   w_L = w_i + s / 4 [(1 - kappa s) D- + (1 + kappa s) D+],
//   s = max(0, (2 D- D+ + eps) / (D-^2 + D+^2 + eps)),
//
// and w_R the mirror image from cell i+1. On smooth monotone data s = 1 - O(h^2), so the face
// value is that of the unlimited kappa-scheme (third order for kappa = 1/3, the default) up to
// O(h^3); at a local extremum s = 0 and the face value is the cell value (first order); for
// kappa in [-1, 1] the face value stays between w_i and w_{i+1} (no new extrema). Mirroring the
// stencil swaps w_L and w_R exactly (bit for bit). The constant eps removes the 0/0; it is in
// units of the squared variable, so jumps below about sqrt(eps) are not limited. s is continuous
// in D- and D+: were it cut to zero wherever D- D+ <= 0, a round-off change of a vanishing
// difference would switch s between 0 and eps / (D^2 + eps), up to 1/2 for D ~ sqrt(eps), and
// move the face value by about sqrt(eps); on the wing that grew the round-off asymmetry of the
// grid to 1e-8 in the mirror-image flow.
#pragma once

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/lanes.hpp"
#include "core/state.hpp"

namespace rollsim::flux {

struct MusclCoeffs {
  double epsilon = 1e-12;    // van Albada's constant; >= 0, in squared (nondimensional) units
  double kappa = 1.0 / 3.0;  // kappa-scheme: 1/3 upwind-biased third order, 0 Fromm, -1 upwind

  bool operator==(const MusclCoeffs&) const = default;
};

// Throws std::invalid_argument naming the field and the problem.
inline void validate(const MusclCoeffs& c) {
  const auto fail = [](const std::string& field, double value, const std::string& problem) {
    throw std::invalid_argument("numerics.muscl." + field + ": " + std::to_string(value) + " " +
                                problem);
  };
  // NaN is caught on its own: an ordered comparison with it raises FE_INVALID under FP traps.
  if (std::isnan(c.epsilon)) fail("epsilon", c.epsilon, "is not a number");
  if (c.epsilon < 0.0) fail("epsilon", c.epsilon, "is below 0");
  if (std::isnan(c.kappa)) fail("kappa", c.kappa, "is not a number");
  if (c.kappa < -1.0 || c.kappa > 1.0) fail("kappa", c.kappa, "is not in [-1, 1]");
}

// Van Albada's smoothness factor s in [0, 1]: 1 where D- = D+, 0 at an extremum (D- D+ <= -eps
// / 2), and continuous.
inline double van_albada(double d_minus, double d_plus, double epsilon) {
  const double denominator = d_minus * d_minus + d_plus * d_plus + epsilon;
  if (denominator == 0.0) return 0.0;  // eps = 0 and no differences
  return std::max((2.0 * d_minus * d_plus + epsilon) / denominator, 0.0);
}

// The same for four faces in lanes, the zero denominator's lanes selected instead of branched
// to (they divide by 1, not 0, so that no lane raises FE_INVALID).
inline Lanes van_albada(Lanes d_minus, Lanes d_plus, double epsilon) {
  const Lanes denominator = d_minus * d_minus + d_plus * d_plus + epsilon;
  const LaneMask none = denominator == 0.0;
  const Lanes s = (2.0 * d_minus * d_plus + epsilon) / (none ? broadcast(1.0) : denominator);
  return none ? broadcast(0.0) : larger(s, broadcast(0.0));  // std::max(s, 0.0)'s rule
}

// Limited increment from a cell value to its face value: d_face is the difference across the
// face (w_{i+1} - w_i for the left state), d_away the one on the cell's other side
// (w_i - w_{i-1}). Odd in its arguments: (-a, -b) gives exactly minus the increment of (a, b).
// One formula for one face (T = double) and four in lanes (T = Lanes), so that a lane has the
// one face's bits.
template <class T>
[[gnu::always_inline]] inline T muscl_increment(T d_away, T d_face, const MusclCoeffs& c) {
  const T s = van_albada(d_away, d_face, c.epsilon);
  return 0.25 * s * ((1.0 - c.kappa * s) * d_away + (1.0 + c.kappa * s) * d_face);
}

// Left and right states at the face between w0 and wp1, from the stencil wm1, w0 | wp1, wp2.
inline std::pair<Prim, Prim> muscl_face_states(
    const Prim& wm1, const Prim& w0, const Prim& wp1, const Prim& wp2, const MusclCoeffs& c) {
  Prim left = w0;
  Prim right = wp1;
  for (int v = 0; v < 5; ++v) {
    const double d_face = wp1[v] - w0[v];
    left[v] += muscl_increment(w0[v] - wm1[v], d_face, c);
    right[v] -= muscl_increment(wp2[v] - wp1[v], d_face, c);
  }
  return {left, right};
}

// The face states of four faces at once (tests/solver/muscl_test.cpp: each lane has the one-face
// kernel's bits).
struct FaceStateLanes {
  Vec5Lanes left;
  Vec5Lanes right;
};

inline FaceStateLanes muscl_face_states(const Vec5Lanes& wm1,
                                        const Vec5Lanes& w0,
                                        const Vec5Lanes& wp1,
                                        const Vec5Lanes& wp2,
                                        const MusclCoeffs& c) {
  FaceStateLanes face;
  for (int v = 0; v < 5; ++v) {
    const Lanes d_face = wp1[v] - w0[v];
    face.left.c[v] = w0[v] + muscl_increment(w0[v] - wm1[v], d_face, c);
    face.right.c[v] = wp1[v] - muscl_increment(wp2[v] - wp1[v], d_face, c);
  }
  return face;
}

}  // namespace rollsim::flux
