// SPDX-License-Identifier: MIT
// The flow solver on the delta-wing grid: free-stream preservation, conservation, symmetry.
#include <gtest/gtest.h>

#include <cmath>

#include "flow/free_stream.hpp"
#include "flow/residual.hpp"
#include "flow/steady.hpp"
#include "grid/c_o_grid.hpp"
#include "grid/deformation.hpp"
#include "time/multigrid.hpp"
#include "time/rk5.hpp"
#include "uniform_flow.hpp"

namespace rollsim::flow {
namespace {

// The tiny grid with the elevons at +10 deg: skewed, stretched and deformed cells.
grid::Block deformed_tiny_block() {
  const grid::CoGrid g = grid::generate_c_o_grid(grid::grid_preset("tiny"));
  Array3<Vec3> nodes = g.nodes;
  grid::ElevonDeformation(g, grid::ElevonSpec{}).deform(10.0, nodes);
  return grid::make_block(g.topology, std::move(nodes));
}

struct SchemeCase {
  const char* name;
  SchemeKind kind;
};

class FreeStream : public ::testing::TestWithParam<SchemeCase> {};

// A uniform flow is an exact solution of the discrete equations on any closed cells: with the
// wall replaced by free-stream ghosts, it must stay uniform through multigrid cycles, with the
// apex line, the O closure, the wake cut and the characteristic far field all active.
TEST_P(FreeStream, IsPreservedOnTheDeformedGrid) {
  NumericsSettings numerics;
  numerics.scheme = GetParam().kind;
  const Gas gas;
  const Prim w_inf = free_stream_state(0.5, 17.0, 20.0, gas);
  bc::BlockBoundaries bc = bc::c_o_boundaries();
  bc.k_min = bc::Side::kFixed;
  FlowLevel fine =
      make_flow_level(deformed_tiny_block(), bc, flux::make_scheme(numerics, 0), gas, w_inf);
  time::Multigrid mg(
      std::move(fine), numerics, time::MultigridOptions{}, time::PseudoTime{numerics.cfl, {}});
  ASSERT_EQ(mg.levels(), 3);
  double residual = 0.0;
  for (int cycle = 0; cycle < 50; ++cycle) residual = mg.cycle();
  EXPECT_LT(residual, 1e-13);
  EXPECT_LT(max_deviation(mg.finest(), to_cons(w_inf, gas)), 1e-13);
}

INSTANTIATE_TEST_SUITE_P(Schemes,
                         FreeStream,
                         ::testing::Values(SchemeCase{"jst", SchemeKind::kJst},
                                           SchemeCase{"roe_muscl", SchemeKind::kRoeMuscl}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace rollsim::flow
