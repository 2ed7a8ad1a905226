// SPDX-License-Identifier: MIT
// The coupled free-to-roll simulation on the tiny grid: a restart that continues bit for bit
// for every coupling, the time accuracy of the flow in a forced roll oscillation, and the
// physics of an elevon step (its sign and its mirror image).
#include "flow/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <optional>

namespace rollsim::flow {
namespace {

// A short run on the tiny grid: the steady start loosely converged, few inner cycles.
CaseSpec tiny_case(CouplingKind coupling) {
  CaseSpec spec;
  spec.grid.preset = "tiny";
  spec.steady.max_cycles = 40;
  spec.time.dtau = 0.5;
  spec.time.inner_max_cycles = 4;
  spec.motion.coupling = coupling;
  spec.motion.amplitude_deg = 4.0;
  spec.motion.reduced_frequency = 0.5;
  // The elevons move from the first step on.
  spec.schedule.preset = "custom";
  spec.schedule.segments = {{SegmentKind::kRamp, 0.0, 2.0, 0.0, 5.0, 0.0},
                            {SegmentKind::kHold, 2.0, 100.0, 5.0, 5.0, 0.0}};
  return spec;
}

bool bitwise_equal(const Array3<Cons>& a, const Array3<Cons>& b) {
  return a.ni() == b.ni() && a.nj() == b.nj() && a.nk() == b.nk() &&
         (a.size() == 0 || std::memcmp(a.data(), b.data(), a.size() * sizeof(Cons)) == 0);
}

class Restart : public ::testing::TestWithParam<CouplingKind> {};

// N steps against N/2, a new simulation from the state, and N/2 more: the same histories and
// states. The state must carry both time levels, the grid poses and the roll history.
void expect_bit_for_bit_restart(const CaseSpec& spec) {
  Simulation straight = Simulation::start(spec);
  const SimulationState start = straight.state();
  for (int n = 0; n < 6; ++n) straight.physical_step();

  Simulation first_half = Simulation::resume(spec, start);
  for (int n = 0; n < 3; ++n) first_half.physical_step();
  Simulation second_half = Simulation::resume(spec, first_half.state());
  for (int n = 0; n < 3; ++n) second_half.physical_step();

  const SimulationState& a = straight.state();
  const SimulationState& b = second_half.state();
  EXPECT_EQ(a.step, 6);
  EXPECT_EQ(a.history, b.history);
  EXPECT_EQ(a.roll, b.roll);
  EXPECT_EQ(a.pose, b.pose);
  EXPECT_EQ(a.pose_prev, b.pose_prev);
  EXPECT_TRUE(bitwise_equal(a.U, b.U));
  EXPECT_TRUE(bitwise_equal(a.U_prev, b.U_prev));
  // The run really moved: the elevons, and the roll unless it is held.
  EXPECT_GT(a.pose.delta_deg, 4.0);
  if (spec.motion.coupling != CouplingKind::kFixed) {
    EXPECT_NE(a.pose.phi, 0.0);
  }
}

TEST_P(Restart, ContinuesBitForBit) { expect_bit_for_bit_restart(tiny_case(GetParam())); }

// The implicit smoother keeps no state between pseudo-time steps either, for both schemes (with
// roe-muscl it also runs on the coarse levels).
TEST(Restart, ContinuesBitForBitWithTheLuSgsSmoother) {
  for (SchemeKind scheme : {SchemeKind::kJst, SchemeKind::kRoeMuscl}) {
    CaseSpec spec = tiny_case(CouplingKind::kTrapezoidal);
    spec.numerics.scheme = scheme;
    spec.numerics.smoother = SmootherKind::kLuSgs;
    expect_bit_for_bit_restart(spec);
  }
}

// The extrapolated start reads level n - 1, which the state carries.
TEST(Restart, ContinuesBitForBitFromExtrapolatedStarts) {
  CaseSpec spec = tiny_case(CouplingKind::kTrapezoidal);
  spec.time.inner_start = InnerStartKind::kExtrapolated;
  expect_bit_for_bit_restart(spec);
  Simulation sim = Simulation::start(spec);
  for (int n = 0; n < 6; ++n) sim.physical_step();
  EXPECT_GT(sim.costs().extrapolated_starts, 0);  // so the restart crossed extrapolated starts
}

// Anderson's differences belong to one step, so a checkpoint between steps needs none of them.
TEST(Restart, ContinuesBitForBitWithAndersonAcceleration) {
  CaseSpec spec = tiny_case(CouplingKind::kTrapezoidal);
  spec.time.inner_anderson_depth = 3;
  expect_bit_for_bit_restart(spec);
  // The acceleration did act in the steps the restart crossed.
  const auto six_steps = [](const CaseSpec& c) {
    Simulation sim = Simulation::start(c);
    for (int n = 0; n < 6; ++n) sim.physical_step();
    return sim.state().history;
  };
  CaseSpec plain = spec;
  plain.time.inner_anderson_depth = 0;
  EXPECT_NE(six_steps(spec), six_steps(plain));
}

INSTANTIATE_TEST_SUITE_P(Couplings,
                         Restart,
                         ::testing::Values(CouplingKind::kTransferMatrix,
                                           CouplingKind::kTrapezoidal,
                                           CouplingKind::kBdf2,
                                           CouplingKind::kPrescribed,
                                           CouplingKind::kFixed),
                         [](const auto& info) {
                           switch (info.param) {
                             case CouplingKind::kTransferMatrix:
                               return "transfer_matrix";
                             case CouplingKind::kTrapezoidal:
                               return "trapezoidal";
                             case CouplingKind::kBdf2:
                               return "bdf2";
                             case CouplingKind::kPrescribed:
                               return "prescribed";
                             case CouplingKind::kFixed:
                               return "fixed";
                           }
                           return "unknown";
                         });

TEST(Simulation, ResumeRefusesAStateWhoseHistoryDoesNotMatchItsStep) {
  const CaseSpec spec = tiny_case(CouplingKind::kTrapezoidal);
  SimulationState state = Simulation::start(spec).state();
  state.step = 3;
  EXPECT_THROW(Simulation::resume(spec, state), std::invalid_argument);
}

// A forced roll oscillation phi = 5 deg sin(k tau) on tiny to tau_end, each step converged to
// inner_drop orders (the C_l test off).
CaseSpec forced_oscillation_case(double k, double dtau, double tau_end, double inner_drop) {
  CaseSpec spec = tiny_case(CouplingKind::kPrescribed);
  spec.schedule.preset = "none";
  spec.schedule.segments.clear();
  spec.steady.max_cycles = 200;
  spec.motion.amplitude_deg = 5.0;
  spec.motion.reduced_frequency = k;
  spec.time.dtau = dtau;
  spec.time.tau_end = tau_end;
  spec.time.inner_max_cycles = 200;
  spec.time.inner_residual_drop = inner_drop;
  spec.time.inner_cl_change = 0.0;
  return spec;
}

// C_l at tau = 1 of a forced roll oscillation, the inner iterations converged far below the time
// error.
double forced_oscillation_cl(double dtau) {
  Simulation sim = Simulation::start(forced_oscillation_case(1.0, dtau, 1.0, 3.0));
  while (!sim.finished()) sim.physical_step();
  EXPECT_DOUBLE_EQ(sim.tau(), 1.0);
  return sim.state().history.back().Cl;
}

// BDF2 (after one BDF1 step) is second order in time: the differences between C_l at dtau, dtau/2
// and dtau/4 fall by 4 per halving.
TEST(Simulation, ForcedRollOscillationIsSecondOrderInTime) {
  const double c1 = forced_oscillation_cl(0.2);
  const double c2 = forced_oscillation_cl(0.1);
  const double c4 = forced_oscillation_cl(0.05);
  const double order = std::log2(std::abs(c1 - c2) / std::abs(c2 - c4));
  RecordProperty("observed_order", std::to_string(order));
  EXPECT_GT(order, 1.8) << "C_l " << c1 << ", " << c2 << ", " << c4;
  EXPECT_GT(std::abs(c1 - c4), 1e-6);  // the motion does change C_l
}

// b's history against a's, the same case solved differently: every step of b reached its 2-order
// drop, and C_l stays within 2 % of the range it covers (at least min_range) in a, the inner
// convergence error. Returns the largest C_l difference over that range.
double expect_same_history_within_inner_error(const std::vector<StepRecord>& a,
                                              const std::vector<StepRecord>& b,
                                              double min_range) {
  EXPECT_EQ(a.size(), b.size());
  if (a.size() != b.size()) return 1.0;
  double cl_range = 0.0;
  double cl_difference = 0.0;
  for (std::size_t n = 1; n < a.size(); ++n) {
    SCOPED_TRACE("step " + std::to_string(n));
    EXPECT_GE(b[n].inner_drop_orders, 2.0);
    cl_range = std::max(cl_range, std::abs(a[n].Cl - a[0].Cl));
    cl_difference = std::max(cl_difference, std::abs(a[n].Cl - b[n].Cl));
  }
  EXPECT_GT(cl_range, min_range);
  EXPECT_LT(cl_difference, 0.02 * cl_range);
  return cl_difference / cl_range;
}

// A forced roll oscillation over about half a period, each step converged to a 2-order drop.
Simulation forced_oscillation(InnerStartKind inner_start, int anderson_depth = 0) {
  CaseSpec spec = forced_oscillation_case(0.5, 0.2, 6.0, 2.0);
  spec.time.inner_start = inner_start;
  spec.time.inner_anderson_depth = anderson_depth;
  Simulation sim = Simulation::start(spec);
  while (!sim.finished()) sim.physical_step();
  return sim;
}

// Started from the extrapolation, a step reaches the residual it would reach from U^n (its drop
// is measured from there) in fewer cycles, and the history is the same to within the inner
// convergence error.
TEST(Simulation, ExtrapolatedStartsReachTheSameResidualInFewerCycles) {
  const Simulation previous = forced_oscillation(InnerStartKind::kPrevious);
  const Simulation extrapolated = forced_oscillation(InnerStartKind::kExtrapolated);
  const double cl_difference = expect_same_history_within_inner_error(
      previous.state().history, extrapolated.state().history, 1e-4);
  EXPECT_GT(extrapolated.costs().extrapolated_starts, 0);
  EXPECT_EQ(previous.costs().extrapolated_starts, 0);
  EXPECT_LT(extrapolated.costs().inner_cycles, 0.8 * previous.costs().inner_cycles);
  RecordProperty("cl_difference_over_range", std::to_string(cl_difference));
  RecordProperty("inner_cycles",
                 std::to_string(previous.costs().inner_cycles) + " from U^n, " +
                     std::to_string(extrapolated.costs().inner_cycles) + " extrapolated");
}

// Anderson acceleration of the inner cycles: each step still reaches its drop, in fewer cycles,
// and the history is the same to within the inner convergence error.
TEST(Simulation, AndersonAccelerationReachesTheSameDropInFewerCycles) {
  const Simulation plain = forced_oscillation(InnerStartKind::kPrevious);
  const Simulation accelerated = forced_oscillation(InnerStartKind::kPrevious, 4);
  const double cl_difference = expect_same_history_within_inner_error(
      plain.state().history, accelerated.state().history, 1e-4);
  EXPECT_LT(accelerated.costs().inner_cycles, 0.85 * plain.costs().inner_cycles);
  RecordProperty("cl_difference_over_range", std::to_string(cl_difference));
  RecordProperty("inner_cycles",
                 std::to_string(plain.costs().inner_cycles) + " plain, " +
                     std::to_string(accelerated.costs().inner_cycles) + " with depth 4");
}

// time.inner_multigrid is dual time's alone: the steady start keeps numerics.multigrid, the same
// multigrid given explicitly changes nothing, and a single grid converges each step to the same
// drop in more cycles.
TEST(Simulation, InnerMultigridDrivesTheInnerCyclesAndLeavesTheSteadyStart) {
  const auto run = [](std::optional<MultigridSettings> inner) {
    CaseSpec spec = forced_oscillation_case(0.5, 0.2, 2.0, 2.0);
    spec.time.inner_multigrid = inner;
    Simulation sim = Simulation::start(spec);
    while (!sim.finished()) sim.physical_step();
    return sim;
  };
  const Simulation steady_levels = run(std::nullopt);
  const CaseSpec base = forced_oscillation_case(0.5, 0.2, 2.0, 2.0);
  const Simulation explicit_levels = run(base.numerics.multigrid);
  MultigridSettings single_grid;
  single_grid.levels = 1;
  const Simulation single = run(single_grid);

  const std::vector<StepRecord>& a = steady_levels.state().history;
  EXPECT_EQ(explicit_levels.state().history, a);
  EXPECT_TRUE(bitwise_equal(explicit_levels.state().U, steady_levels.state().U));
  EXPECT_EQ(single.state().history.front(), a.front());  // the same steady start
  expect_same_history_within_inner_error(a, single.state().history, 1e-5);
  EXPECT_GT(single.costs().inner_cycles, steady_levels.costs().inner_cycles);
  RecordProperty("inner_cycles",
                 std::to_string(steady_levels.costs().inner_cycles) + " with 3 levels, " +
                     std::to_string(single.costs().inner_cycles) + " single grid");
}

// A run whose elevons step to delta_deg over tau in [0, 2] and hold, free to roll.
std::vector<StepRecord> elevon_step(double delta_deg) {
  CaseSpec spec = tiny_case(CouplingKind::kTrapezoidal);
  spec.schedule.segments = {{SegmentKind::kRamp, 0.0, 2.0, 0.0, delta_deg, 0.0},
                            {SegmentKind::kHold, 2.0, 100.0, delta_deg, delta_deg, 0.0}};
  spec.time.tau_end = 5.0;
  spec.time.inner_max_cycles = 8;
  Simulation sim = Simulation::start(spec);
  while (!sim.finished()) sim.physical_step();
  return sim.state().history;
}

// testcase.md: a positive deflection is a positive rolling moment, which rolls the wing
// starboard up (phi > 0); the deflection -delta is the mirror image, so the history is too.
TEST(Simulation, ElevonStepRollsStarboardUpAndItsMirrorImageRollsPortUp) {
  const std::vector<StepRecord> up = elevon_step(5.0);
  const std::vector<StepRecord> down = elevon_step(-5.0);
  ASSERT_EQ(up.size(), 11u);
  ASSERT_EQ(down.size(), up.size());
  EXPECT_GT(up[4].Cl, 0.0);  // tau = 2, the ramp's end
  EXPECT_GT(up.back().phi_deg, 0.0);
  EXPECT_GT(up.back().dphi_dtau, 0.0);
  double scale = 0.0;
  for (const StepRecord& r : up) scale = std::max(scale, std::abs(r.phi_deg));
  ASSERT_GT(scale, 1e-3);
  for (std::size_t n = 0; n < up.size(); ++n) {
    SCOPED_TRACE("step " + std::to_string(n));
    EXPECT_NEAR(down[n].phi_deg, -up[n].phi_deg, 1e-9 * scale);
    EXPECT_NEAR(down[n].dphi_dtau, -up[n].dphi_dtau, 1e-9 * scale);
    EXPECT_NEAR(down[n].Cl, -up[n].Cl, 1e-10);
    EXPECT_NEAR(down[n].Cn, -up[n].Cn, 1e-10);
    EXPECT_NEAR(down[n].CL, up[n].CL, 1e-10);
    EXPECT_EQ(down[n].inner_cycles, up[n].inner_cycles);
  }
}

}  // namespace
}  // namespace rollsim::flow
