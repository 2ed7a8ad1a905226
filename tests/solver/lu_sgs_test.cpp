// SPDX-License-Identifier: MIT
// LU-SGS's coupling kernels: each lane of four cells, and the split into the neighbour's part
// and its increment's, give the bits of the one-cell formula the sweeps used cell by cell.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "core/lanes.hpp"
#include "core/state.hpp"
#include "random_states.hpp"
#include "time/lu_sgs_kernels.hpp"

namespace rollsim::time {
namespace {

using lu_sgs_detail::Coupling;

// (A dU - omega lambda dU) / 2 through S as the sweeps formed it one cell at a time.
Vec5 one_cell_coupling(
    const Cons& u, const Prim& w, const Vec5& du, const Vec3& S, double g, double omega) {
  const Gas gas;
  if (S.isZero(0.0)) return Vec5::Zero();
  const Vec5 dF = euler_flux_differential(u, w, du, S, g, gas);
  const double radius = omega * spectral_radius(w, S, g, gas);
  Vec5 c;
  for (int v = 0; v < 5; ++v) c[v] = 0.5 * (dF[v] - radius * du[v]);
  return c;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Random neighbours, increments, faces (one in five collapsed, +0 or -0 components) and face
// speeds (zero, of either sign, on a fixed face), four at a time.
TEST(LuSgs, CouplingOfFourCellsIsEachCellsOwn) {
  std::mt19937 rng(28);
  std::uniform_real_distribution<double> increment(-0.5, 0.5);
  std::uniform_real_distribution<double> speed(-1.0, 1.0);
  const double gamma = Gas{}.gamma;
  int differing = 0;
  int collapsed = 0;
  int open = 0;
  for (int group = 0; group < 2000; ++group) {
    const double omega = group % 2 == 0 ? 1.0 : 1.0 + 1.0 / 3.0;
    Cons u[kLanes];
    Prim w[kLanes];
    Vec5 du[kLanes];
    Vec3 S[kLanes];
    double g[kLanes];
    for (int l = 0; l < kLanes; ++l) {
      w[l] = testing::random_prim(rng);
      u[l] = to_cons(w[l], Gas{});
      for (int v = 0; v < 5; ++v) du[l][v] = increment(rng);
      S[l] = testing::random_vector(rng);
      if (rng() % 5 == 0) S[l] = rng() % 2 == 0 ? Vec3(0.0, -0.0, 0.0) : Vec3::Zero();
      g[l] = group % 3 == 0 ? (rng() % 2 == 0 ? 0.0 : -0.0) : speed(rng);
    }
    const auto lanes = [&](const auto& component) {
      return Lanes{component(0), component(1), component(2), component(3)};
    };
    Vec5Lanes U;
    Vec5Lanes W;
    Vec5Lanes dU;
    for (int v = 0; v < 5; ++v) {
      U.c[v] = lanes([&](int l) { return u[l][v]; });
      W.c[v] = lanes([&](int l) { return w[l][v]; });
      dU.c[v] = lanes([&](int l) { return du[l][v]; });
    }
    Vec3Lanes area;
    for (int d = 0; d < 3; ++d) area.c[d] = lanes([&](int l) { return S[l][d]; });
    const Lanes speeds = lanes([&](int l) { return g[l]; });
    const Vec5Lanes four = lu_sgs_detail::coupling(U, W, dU, area, speeds, omega, gamma);
    // The row's split: the neighbour's part in lanes, the increment's one lane at a time.
    const Coupling<Lanes> part =
        lu_sgs_detail::coupling_of(U[4], W.c, area.c, speeds, omega, gamma);
    for (int l = 0; l < kLanes; ++l) {
      const Vec5 expected = one_cell_coupling(u[l], w[l], du[l], S[l], g[l], omega);
      Coupling<double> c;
      for (int d = 0; d < 3; ++d) {
        c.S[d] = part.S[d][l];
        c.vel[d] = part.vel[d][l];
      }
      c.V = part.V[l];
      c.V_rel = part.V_rel[l];
      c.half_q2 = part.half_q2[l];
      c.enthalpy = part.enthalpy[l];
      c.radius = part.radius[l];
      double split[5];
      lu_sgs_detail::apply(c, du[l].data(), gamma, split);
      const bool is_open = !S[l].isZero(0.0);
      collapsed += is_open ? 0 : 1;
      open += is_open && expected.squaredNorm() > 0.0 ? 1 : 0;
      for (int v = 0; v < 5; ++v) {
        const bool same =
            same_bits(four[v][l], expected[v]) && (!is_open || same_bits(split[v], expected[v]));
        differing += same ? 0 : 1;
      }
    }
  }
  EXPECT_EQ(differing, 0);
  EXPECT_GT(collapsed, 1000);
  EXPECT_GT(open, 6000);
}

}  // namespace
}  // namespace rollsim::time
