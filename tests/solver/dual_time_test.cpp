// SPDX-License-Identifier: MIT
// Dual time on the moving grid: swept volumes that close every cell, and the geometric
// conservation law (a uniform flow stays uniform on the rolling, deforming grid).
#include "time/dual_time.hpp"

#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>

#include "flow/free_stream.hpp"
#include "grid/c_o_grid.hpp"
#include "grid/grid_motion.hpp"
#include "grid/metrics.hpp"
#include "scheme_cases.hpp"
#include "time/multigrid.hpp"
#include "uniform_flow.hpp"

namespace rollsim::time {
namespace {

using rollsim::testing::kSchemesAndSmoothers;
using rollsim::testing::scheme_case_name;
using rollsim::testing::SchemeCase;

// The outward sum over the six faces of cell (i, j, k).
double cell_sum(const grid::FaceScalars& f, int i, int j, int k) {
  return f.i(i + 1, j, k) - f.i(i, j, k) + f.j(i, j + 1, k) - f.j(i, j, k) + f.k(i, j, k + 1) -
         f.k(i, j, k);
}

// The grid's nodes after a roll and random displacements of the size of the near-wall cells.
Array3<Vec3> rolled_and_jittered(const grid::CoGrid& g) {
  Array3<Vec3> to = g.nodes;
  std::mt19937 random(7);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  for (Vec3& x : to) {
    x = grid::roll_about_x(x, 0.3) + 0.01 * Vec3(jitter(random), jitter(random), jitter(random));
  }
  return to;
}

TEST(SweptVolumes, AddUpToTheVolumeChangeOfEveryCell) {
  const grid::CoGrid g = grid::generate_c_o_grid(grid::grid_preset("tiny"));
  const Array3<Vec3> to = rolled_and_jittered(g);
  const grid::Metrics before = grid::compute_metrics(g.nodes);
  const grid::Metrics after = grid::compute_metrics(to);
  const grid::FaceScalars swept = grid::swept_volumes(g.nodes, to);
  double worst = 0.0;
  double largest = 0.0;
  double largest_volume = 0.0;
  for (int k = 0; k < before.volume.nk(); ++k) {
    for (int j = 0; j < before.volume.nj(); ++j) {
      for (int i = 0; i < before.volume.ni(); ++i) {
        const double change = after.volume(i, j, k) - before.volume(i, j, k);
        worst = std::max(worst, std::abs(cell_sum(swept, i, j, k) - change));
        largest = std::max(largest, std::abs(change));
        largest_volume = std::max(largest_volume, before.volume(i, j, k));
      }
    }
  }
  ASSERT_GT(largest, 1e-3);
  // Round-off of the volume formula, which scales with the largest (far-field) cells.
  EXPECT_LT(worst, 1e-14 * largest_volume) << "largest volume " << largest_volume;
}

// The volume a face a-b-c-d sweeps to a'-b'-c'-d', written for one face with Eigen (Davies and
// Salmond's triple products, as grid/metrics.cpp has them): the bits every lane must give.
double one_face_swept_volume(const std::array<Vec3, 4>& from, const std::array<Vec3, 4>& to) {
  const Vec3& x0 = from[0];
  const Vec3& x1 = from[1];
  const Vec3& x2 = from[3];
  const Vec3& x3 = from[2];
  const Vec3& x4 = to[0];
  const Vec3& x5 = to[1];
  const Vec3& x6 = to[3];
  const Vec3& x7 = to[2];
  const Vec3 d72 = x7 - x2;
  const Vec3 d74 = x7 - x4;
  return ((x7 - x1 + x6 - x0).dot(d72.cross(x3 - x0)) + (x6 - x0).dot((d72 + x5 - x0).cross(d74)) +
          (x7 - x1).dot((x5 - x0).cross(d74 + x3 - x0))) /
         12.0;
}

TEST(SweptVolumes, EveryFaceGetsTheOneFaceFormulasBits) {
  const grid::CoGrid g = grid::generate_c_o_grid(grid::grid_preset("tiny"));
  const Array3<Vec3> to = rolled_and_jittered(g);
  const grid::FaceScalars swept = grid::swept_volumes(g.nodes, to);
  using Corners = std::array<std::array<int, 3>, 4>;
  // Each family's corners from node (i, j, k), in the orientation of its positive index.
  const auto expect_family = [&](const Array3<double>& family,
                                 const Corners& corners,
                                 const char* name) {
    const auto quad = [&](const Array3<Vec3>& x, int i, int j, int k) {
      std::array<Vec3, 4> q;
      for (int c = 0; c < 4; ++c) q[c] = x(i + corners[c][0], j + corners[c][1], k + corners[c][2]);
      return q;
    };
    for (int k = 0; k < family.nk(); ++k) {
      for (int j = 0; j < family.nj(); ++j) {
        for (int i = 0; i < family.ni(); ++i) {
          const double expected = one_face_swept_volume(quad(g.nodes, i, j, k), quad(to, i, j, k));
          EXPECT_EQ(std::bit_cast<std::uint64_t>(family(i, j, k)),
                    std::bit_cast<std::uint64_t>(expected))
              << name << " face " << i << " " << j << " " << k;
        }
      }
    }
  };
  expect_family(swept.i, Corners{{{0, 0, 0}, {0, 1, 0}, {0, 1, 1}, {0, 0, 1}}}, "i");
  expect_family(swept.j, Corners{{{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}}}, "j");
  expect_family(swept.k, Corners{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}}, "k");
}

TEST(SweptVolumes, ArePositiveAlongTheFaceVectorAndZeroForARigidSlide) {
  const grid::CoGrid g = grid::generate_c_o_grid(grid::grid_preset("tiny"));
  Array3<Vec3> to = g.nodes;
  // A translation along x sweeps volume through i faces but changes no cell.
  for (Vec3& x : to) x += Vec3(0.1, 0.0, 0.0);
  const grid::FaceScalars swept = grid::swept_volumes(g.nodes, to);
  const grid::Metrics m = grid::compute_metrics(g.nodes);
  // Every face sweeps S . (0.1, 0, 0) for a uniform translation.
  double worst = 0.0;
  for (int k = 0; k < m.face_i.nk(); ++k) {
    for (int j = 0; j < m.face_i.nj(); ++j) {
      for (int i = 0; i < m.face_i.ni(); ++i) {
        worst = std::max(worst, std::abs(swept.i(i, j, k) - 0.1 * m.face_i(i, j, k).x()));
      }
    }
  }
  EXPECT_LT(worst, 1e-13);
}

// The coupled run rolls the deflected grid's metrics instead of recomputing them from the rolled
// nodes: the nodes must be those of GridMotion::place bit for bit, the face vectors and volumes
// those of the rolled nodes to round-off.
TEST(RolledBlock, HasTheNodesAndMetricsOfTheRolledGrid) {
  const grid::CoGrid g = grid::generate_c_o_grid(grid::grid_preset("tiny"));
  const grid::GridMotion motion(g, grid::ElevonSpec{});
  Array3<Vec3> deflected;
  motion.deflect(7.0, deflected);
  const grid::Block at_rest = grid::make_block(g.topology, deflected);
  grid::Block rolled = at_rest;
  const double phi = 0.7;
  grid::roll_block(at_rest, phi, rolled);
  Array3<Vec3> placed;
  motion.place(phi, 7.0, placed);
  ASSERT_EQ(rolled.nodes.size(), placed.size());
  for (std::size_t p = 0; p < placed.size(); ++p) {
    ASSERT_EQ(rolled.nodes.data()[p], placed.data()[p]) << "node " << p;
  }
  const grid::Metrics direct = grid::compute_metrics(placed);
  const auto worst_of = [](const Array3<Vec3>& a, const Array3<Vec3>& b) {
    double worst = 0.0;
    for (std::size_t f = 0; f < a.size(); ++f) {
      worst = std::max(worst, (a.data()[f] - b.data()[f]).norm() / (b.data()[f].norm() + 1e-300));
    }
    return worst;
  };
  EXPECT_LT(worst_of(rolled.metrics.face_i, direct.face_i), 1e-12);
  EXPECT_LT(worst_of(rolled.metrics.face_j, direct.face_j), 1e-12);
  EXPECT_LT(worst_of(rolled.metrics.face_k, direct.face_k), 1e-12);
  double worst_volume = 0.0;
  for (std::size_t c = 0; c < direct.volume.size(); ++c) {
    worst_volume = std::max(worst_volume,
                            std::abs(rolled.metrics.volume.data()[c] - direct.volume.data()[c]) /
                                direct.volume.data()[c]);
  }
  EXPECT_LT(worst_volume, 1e-12);
  // And a roll back to phi = 0 is the grid at rest.
  grid::roll_block(rolled, -phi, rolled);
  EXPECT_LT(worst_of(rolled.metrics.face_i, at_rest.metrics.face_i), 1e-12);
}

class GeometricConservation : public ::testing::TestWithParam<SchemeCase> {};

// BDF1 then BDF2 steps with large, irregular motions: the roll phi(tau) and the elevons
// delta(tau) of the deforming grid, with free-stream ghosts in place of the wall. The swept
// volumes give the face speeds; any inconsistency between them and the volume change would
// act as a mass source and show at the first step.
TEST_P(GeometricConservation, UniformFlowStaysUniformOnTheRollingDeformingGrid) {
  NumericsSettings numerics;
  numerics.scheme = GetParam().kind;
  numerics.smoother = GetParam().smoother;
  const Gas gas;
  const Prim w_inf = flow::free_stream_state(0.5, 17.0, 0.0, gas);
  const Cons u_inf = to_cons(w_inf, gas);
  const grid::CoGrid g = grid::generate_c_o_grid(grid::grid_preset("tiny"));
  const grid::GridMotion motion(g, grid::ElevonSpec{});
  bc::BlockBoundaries bc = bc::c_o_boundaries();
  bc.k_min = bc::Side::kFixed;
  const double dtau = 0.4;
  const auto pose = [](int n) {
    const double tau = 0.4 * n;
    return std::pair{0.5 * std::sin(0.9 * tau), 10.0 * std::sin(1.3 * tau + 0.4)};
  };
  Array3<Vec3> now;
  motion.place(pose(0).first, pose(0).second, now);
  auto mg = make_multigrid(
      flow::make_flow_level(
          grid::make_block(g.topology, now), bc, flux::make_scheme(numerics, 0), gas, w_inf),
      numerics);
  Array3<Cons> U_now(g.topology.ni - 1, g.topology.nj - 1, g.topology.nk - 1, u_inf);
  Array3<Cons> U_prev;
  Array3<double> V_now = mg->finest().block.metrics.volume;
  Array3<double> V_prev;
  grid::FaceScalars swept_now;
  for (int n = 0; n < 6; ++n) {
    const BackwardDifference bdf = n == 0 ? kBdf1 : kBdf2;
    // As the coupled run moves it: the levels deflected at rest, then rolled.
    Array3<Vec3> at_rest;
    motion.deflect(pose(n + 1).second, at_rest);
    mg->roll_levels(mg->level_blocks(grid::make_block(g.topology, std::move(at_rest))),
                    pose(n + 1).first);
    flow::FlowLevel& fine = mg->finest();
    const Array3<Vec3> next = fine.block.nodes;
    grid::FaceScalars swept_new = grid::swept_volumes(now, next);
    mg->set_face_speeds(gcl_face_speeds(bdf, dtau, swept_new, swept_now));
    fine.physical_source = physical_source(bdf, dtau, V_now, U_now, V_prev, U_prev);
    mg->set_physical_rate(bdf.c_new / dtau);
    double residual = 0.0;
    for (int cycle = 0; cycle < 5; ++cycle) residual = mg->cycle();
    EXPECT_LT(residual, 1e-12) << "step " << n + 1;
    EXPECT_LT(flow::max_deviation(mg->finest(), u_inf), 1e-12) << "step " << n + 1;
    U_prev = U_now;
    V_prev = V_now;
    V_now = mg->finest().block.metrics.volume;
    swept_now = std::move(swept_new);
    now = std::move(next);
  }
}

INSTANTIATE_TEST_SUITE_P(Schemes, GeometricConservation, kSchemesAndSmoothers, scheme_case_name);

}  // namespace
}  // namespace rollsim::time
