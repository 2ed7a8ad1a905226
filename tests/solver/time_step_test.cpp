// SPDX-License-Identifier: MIT
// The local time step and the directional radii, computed four cells at a time: every cell must
// get the bits of the one-cell formula (Eigen's dot and norm, std::max, sound_speed), the last
// group of a row too, on a deformed, moving grid.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <variant>

#include "flow/free_stream.hpp"
#include "flow/residual.hpp"
#include "grid/c_o_grid.hpp"
#include "grid/deformation.hpp"
#include "random_states.hpp"
#include "scheme_cases.hpp"

namespace rollsim::flow {
namespace {

const Gas kGas;

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

// The tiny grid (9 cells along i: two groups of four and one cell left on every row) with its
// elevons deflected, a random state and random face speeds.
FlowLevel moving_level(const flux::Scheme& scheme) {
  const grid::CoGrid g = grid::generate_c_o_grid(grid::grid_preset("tiny"));
  Array3<Vec3> nodes = g.nodes;
  grid::ElevonDeformation(g, grid::ElevonSpec{}).deform(5.0, nodes);
  const Prim w_inf = free_stream_state(0.5, 17.0, 10.0, kGas);
  FlowLevel L = make_flow_level(
      grid::make_block(g.topology, std::move(nodes)), bc::c_o_boundaries(), scheme, kGas, w_inf);
  std::mt19937 rng(7);
  for (int k = 0; k < L.block.ck(); ++k) {
    for (int j = 0; j < L.block.cj(); ++j) {
      for (int i = 0; i < L.block.ci(); ++i) {
        L.U(i, j, k) = to_cons(rollsim::testing::random_prim(rng), kGas);
      }
    }
  }
  const grid::Metrics& m = L.block.metrics;
  std::uniform_real_distribution<double> speed(-0.2, 0.2);
  const auto random_speeds = [&](const Array3<Vec3>& faces) {
    Array3<double> s(faces.ni(), faces.nj(), faces.nk(), 0.0);
    for (double& x : s) x = speed(rng);
    return s;
  };
  L.block.face_speed = {random_speeds(m.face_i), random_speeds(m.face_j), random_speeds(m.face_k)};
  bc::update_primitives_and_ghosts(L.block, L.bc, L.free_stream, L.gas, L.U, L.W);
  return L;
}

class TimeStep : public ::testing::TestWithParam<rollsim::testing::SchemeCase> {};

TEST_P(TimeStep, EveryCellGetsTheOneCellFormulasBits) {
  NumericsSettings numerics;
  numerics.scheme = GetParam().kind;
  FlowLevel L = moving_level(flux::make_scheme(numerics, 0));
  const double cfl = 2.7;
  update_time_step(L, cfl);
  const grid::Block& g = L.block;
  const grid::Metrics& m = g.metrics;
  const bool scaled = !std::holds_alternative<flux::Upwind>(L.scheme);
  int zero_faces = 0;
  for (int k = 0; k < g.ck(); ++k) {
    for (int j = 0; j < g.cj(); ++j) {
      for (int i = 0; i < g.ci(); ++i) {
        const Prim& w = L.W(i, j, k);
        const Vec3 u = w.velocity();
        const double c = sound_speed(w, kGas);
        const auto radius = [&](const Vec3& s0, const Vec3& s1, double g0, double g1) {
          zero_faces += s0.isZero(0.0) + s1.isZero(0.0);
          return std::max(std::abs(u.dot(s0) - g0) + c * s0.norm(),
                          std::abs(u.dot(s1) - g1) + c * s1.norm());
        };
        const Vec3 lambda(radius(m.face_i(i, j, k),
                                 m.face_i(i + 1, j, k),
                                 g.speed_i(i, j, k),
                                 g.speed_i(i + 1, j, k)),
                          radius(m.face_j(i, j, k),
                                 m.face_j(i, j + 1, k),
                                 g.speed_j(i, j, k),
                                 g.speed_j(i, j + 1, k)),
                          radius(m.face_k(i, j, k),
                                 m.face_k(i, j, k + 1),
                                 g.speed_k(i, j, k),
                                 g.speed_k(i, j, k + 1)));
        const Vec3 phi = scaled ? flux::martinelli_scaled_radii(lambda) : lambda;
        EXPECT_EQ(bits(L.dt_over_volume(i, j, k)), bits(cfl / (lambda[0] + lambda[1] + lambda[2])))
            << "cell " << i << " " << j << " " << k;
        for (int d = 0; d < 3; ++d) {
          EXPECT_EQ(bits(L.phi(i, j, k)[d]), bits(phi[d]))
              << "cell " << i << " " << j << " " << k << ", direction " << d;
        }
      }
    }
  }
  EXPECT_GT(zero_faces, 0);  // the apex line's collapsed faces are among them
}

INSTANTIATE_TEST_SUITE_P(Schemes,
                         TimeStep,
                         rollsim::testing::kSchemes,
                         rollsim::testing::scheme_case_name);

}  // namespace
}  // namespace rollsim::flow
