// SPDX-License-Identifier: MIT
// The matrix dissipation kernel: |A| has the flux Jacobian's eigenvectors with the limited
// eigenvalues, and the face dissipation is zero for a uniform state and odd in its stencil.
#include "flux/jst_matrix.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "random_states.hpp"

namespace rollsim::flux {
namespace {

using rollsim::testing::random_prim;
using rollsim::testing::random_vector;

const Gas kGas;
const JstCoeffs kPaper = from_vis(0.5, 2.0);
const EigenvalueFloors kFloors{0.25, 0.025};  // Swanson and Turkel's: unequal, to tell them apart

struct Waves {
  Vec3 n;                                              // unit normal
  double V_rel;                                        // u . n - x_t . n
  double c;                                            // sound speed
  Cons acoustic_minus, entropy, shear, acoustic_plus;  // right eigenvectors
};

Waves waves_of(const Prim& w, const Vec3& S, double g) {
  const double A = S.norm();
  const Vec3 n = S / A;
  const Vec3 u = w.velocity();
  const double c = sound_speed(w, kGas);
  const double H = total_enthalpy(w, kGas);
  const double V = u.dot(n);
  // A tangent to the face: n crossed with the axis it is least aligned with.
  const Vec3 axis = std::abs(n[0]) < 0.5 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
  const Vec3 t = n.cross(axis).normalized();
  return {n,
          V - g / A,
          c,
          Cons(1.0, u - c * n, H - c * V),
          Cons(1.0, u, 0.5 * u.squaredNorm()),
          Cons(0.0, t, u.dot(t)),
          Cons(1.0, u + c * n, H + c * V)};
}

// face_waves works per unit area: the face's unit normal and its normal speed x_t . S / |S|.
FaceWaves waves_through(const Prim& w, const Cons& du, const Vec3& S, double g) {
  const double A = S.norm();
  return face_waves(w, du, S / A, g / A, kFloors, kGas);
}

void expect_eigenvector(const Prim& w, const Vec3& S, double g, const Cons& r, double lambda) {
  const FaceWaves waves = waves_through(w, r, S, g);
  const Cons expected = lambda * r;
  EXPECT_LT((waves.absolute_jacobian_times.q - expected.q).norm(),
            1e-12 * (1.0 + expected.q.norm()));
  const double radius = spectral_radius(w, S, g, kGas);
  EXPECT_NEAR(waves.radius * S.norm(), radius, 1e-13 * radius);
}

// Each wave is scaled by its own speed, the acoustic ones at least a quarter of the spectral
// radius and the convective ones at least 2.5 % of it.
TEST(JstMatrix, AbsoluteJacobianScalesEachWaveByItsLimitedSpeed) {
  std::mt19937 rng(51);
  int floors_hit = 0;
  for (int trial = 0; trial < 300; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const Prim w = random_prim(rng);
    const Vec3 S = random_vector(rng);
    const double g = 0.3 * random_vector(rng)[0];
    const Waves k = waves_of(w, S, g);
    const double radius = std::abs(k.V_rel) + k.c;
    const double l1 = std::max(std::abs(k.V_rel - k.c), kFloors.acoustic * radius);
    const double l5 = std::max(std::abs(k.V_rel + k.c), kFloors.acoustic * radius);
    const double l2 = std::max(std::abs(k.V_rel), kFloors.convective * radius);
    if (l1 != std::abs(k.V_rel - k.c) || l2 != std::abs(k.V_rel)) ++floors_hit;
    expect_eigenvector(w, S, g, k.acoustic_minus, l1);
    expect_eigenvector(w, S, g, k.entropy, l2);
    expect_eigenvector(w, S, g, k.shear, l2);
    expect_eigenvector(w, S, g, k.acoustic_plus, l5);
  }
  EXPECT_GT(floors_hit, 0);  // the trials reached the limiting too
}

// At the speed of the fluid through a face the entropy and shear waves are hardly damped,
// where the scalar scheme damps them at |u . S| + c |S|.
TEST(JstMatrix, ConvectedWavesAtRestRelativeToTheFaceGetTheFloorOnly) {
  const Prim w(1.0, Vec3(0.0, 0.3, 0.0), 1.0 / 1.4);  // c = 1, moving along the face
  const Vec3 S(2.0, 0.0, 0.0);
  const Waves k = waves_of(w, S, 0.0);
  expect_eigenvector(w, S, 0.0, k.entropy, kFloors.convective * 1.0);
  expect_eigenvector(w, S, 0.0, k.acoustic_plus, 1.0);
}

TEST(JstMatrix, DissipationOfAUniformStateIsExactlyZero) {
  std::mt19937 rng(52);
  const Prim w = random_prim(rng);
  const Cons u = to_cons(w, kGas);
  const Cons d = jst_matrix_dissipation(
      kPaper, kFloors, 1.0, 0.3, u, u, u, u, w, w, random_vector(rng), 0.1, kGas);
  EXPECT_EQ(d, Cons());
}

// The stencil read from the other side gives exactly the opposite flux, so a mirror-symmetric
// flow keeps its symmetry bit for bit.
TEST(JstMatrix, MirroredStencilGivesExactlyTheOppositeDissipation) {
  std::mt19937 rng(53);
  for (int trial = 0; trial < 200; ++trial) {
    const Prim p[4] = {random_prim(rng), random_prim(rng), random_prim(rng), random_prim(rng)};
    Cons u[4];
    for (int c = 0; c < 4; ++c) u[c] = to_cons(p[c], kGas);
    const Vec3 S = random_vector(rng);
    const Cons d = jst_matrix_dissipation(
        kPaper, kFloors, 2.5, 0.04, u[0], u[1], u[2], u[3], p[1], p[2], S, 0.2, kGas);
    const Cons m = jst_matrix_dissipation(
        kPaper, kFloors, 2.5, 0.04, u[3], u[2], u[1], u[0], p[2], p[1], S, 0.2, kGas);
    EXPECT_EQ(m, -d) << "trial " << trial;
  }
}

// With the shock term on, the dissipation of a step is eps2 |A| times the jump, scaled by the
// face coefficient over the face's spectral radius.
TEST(JstMatrix, SecondDifferenceTermIsTheLimitedJacobianTimesTheJump) {
  const Prim left(1.0, Vec3(0.5, 0.1, 0.0), 1.0);
  const Prim right(1.2, Vec3(0.4, 0.0, 0.1), 1.3);
  const Cons ul = to_cons(left, kGas);
  const Cons ur = to_cons(right, kGas);
  const Vec3 S(1.0, 0.2, 0.0);
  const double nu = 1.0;  // eps2 = kappa2 = 0.5 > kappa4: the 4th difference is off
  const Cons d =
      jst_matrix_dissipation(kPaper, kFloors, 1.5, nu, ul, ul, ur, ur, left, right, S, 0.0, kGas);
  const Prim face(Vec5(0.5 * (left.q + right.q)));
  const FaceWaves waves = waves_through(face, kPaper.kappa2 * (ur - ul), S, 0.0);
  const Cons expected =
      (1.5 * S.norm() / spectral_radius(face, S, 0.0, kGas)) * waves.absolute_jacobian_times;
  EXPECT_LT((d.q - expected.q).norm(), 1e-15 * expected.q.norm());
  EXPECT_GT(expected.q.norm(), 0.1);
}

}  // namespace
}  // namespace rollsim::flux
