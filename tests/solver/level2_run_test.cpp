// SPDX-License-Identifier: MIT
// A level-2 run as the run loop drives it: the history of the level-3 format, a restart from its
// checkpoint (relays included) that continues bit for bit, and a mirrored schedule that gives
// the mirrored history (to round-off).
#include "run/level2_run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "case/case_json.hpp"
#include "io/checkpoint.hpp"
#include "scratch_files.hpp"

namespace rollsim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Mirrored hysteresis loops at |phi| in (0, 20): the down sweep has a stable zero at +10 deg,
// the up sweep one at -10 deg; elsewhere C_l = -0.2 phi [rad].
dynamics::AeroTable two_branch_table() {
  dynamics::AeroTable t;
  for (int p = -30; p <= 30; p += 5) {
    const double phi = p;
    const double linear = -0.2 * phi * kDeg;
    const double bump = 0.2 * 10.0 * kDeg;  // shifts the zero from 0 to +-10
    const bool in_loop = std::abs(phi) >= 5.0 && std::abs(phi) < 20.0;
    t.phi_deg.push_back(phi);
    t.up.cl.push_back(in_loop && phi < 0 ? linear - bump : linear);
    t.down.cl.push_back(in_loop && phi > 0 ? linear + bump : linear);
    t.up.cl_delta.push_back(1.0);  // 5 deg of elevon trims at 25 deg, beyond the loop
    t.down.cl_delta.push_back(1.0);
  }
  t.clp = -0.5;
  return t;
}

// The paper schedule on the hysteresis model: the elevons roll the wing beyond the port loop.
CaseSpec hysteresis_case() {
  CaseSpec spec;
  spec.name = "level2 hysteresis";
  spec.model.engine = EngineKind::kLevel2Hysteresis;
  spec.model.table = two_branch_table();
  spec.time.tau_end = 280.0;  // before the bump
  spec.output.checkpoint_every = 1000;
  return spec;
}

std::vector<flow::StepRecord> run_to_end(run::SteppedRun& run) {
  while (!run.finished()) run.physical_step();
  return run.state().history;
}

TEST(Level2Run, WritesTheLevel3HistoryFormat) {
  run::Level2Run run(hysteresis_case());
  const std::vector<flow::StepRecord> h = run_to_end(run);
  ASSERT_EQ(h.size(), 561u);
  EXPECT_EQ(h.back().tau, 280.0);
  EXPECT_EQ(h[0].phi_deg, 0.0);
  for (const flow::StepRecord& r : h) {
    EXPECT_EQ(r.inner_cycles, 0);
    EXPECT_FALSE(r.breakdown_port_x);
  }
  // The elevons at +5 deg (tau 52 to 157) roll it past the loop; after them it stays on the
  // port branch: the equilibrium at +10 deg that the memoryless model cannot reach.
  EXPECT_GT(h[300].phi_deg, 20.0);
  EXPECT_NEAR(h.back().phi_deg, 10.0, 0.5);
  CaseSpec memoryless = hysteresis_case();
  memoryless.model.engine = EngineKind::kLevel2;
  run::Level2Run plain(memoryless);
  EXPECT_NEAR(run_to_end(plain).back().phi_deg, 0.0, 0.5);
}

TEST(Level2Run, ResumedFromItsCheckpointContinuesBitForBit) {
  const CaseSpec spec = hysteresis_case();
  run::Level2Run whole(spec);
  const std::vector<flow::StepRecord> uninterrupted = run_to_end(whole);

  testing::ScratchDirectory dir;
  const std::string path = (dir.path() / "half.h5").string();
  {
    run::Level2Run half(spec);
    // Beyond the port loop: both relays on the down sweep (the starboard one from the start).
    for (int n = 0; n < 250; ++n) half.physical_step();
    ASSERT_EQ(half.state().branches, (std::vector<int>{1, 1}));
    io::write_checkpoint(
        path, {to_json(spec).dump(), run_fingerprint(spec), "1"}, half.tau(), half.state());
  }
  io::Checkpoint c = io::read_checkpoint(path);
  EXPECT_EQ(c.state.branches, (std::vector<int>{1, 1}));
  EXPECT_EQ(c.state.U.size(), 0u) << "level 2 has no flow";
  std::unique_ptr<run::SteppedRun> resumed = run::resume_run(spec, std::move(c.state));
  EXPECT_EQ(run_to_end(*resumed), uninterrupted);
  EXPECT_EQ(resumed->state(), whole.state());
}

TEST(Level2Run, RefusesACheckpointWithTheWrongRelays) {
  const CaseSpec spec = hysteresis_case();
  run::Level2Run run(spec);
  flow::SimulationState state = run.state();
  state.branches = {0};
  EXPECT_THROW(run::resume_run(spec, state), std::invalid_argument);
}

TEST(Level2Run, AMirroredScheduleGivesTheMirroredHistory) {
  CaseSpec spec = hysteresis_case();
  spec.schedule.preset = "custom";
  spec.schedule.segments = {{SegmentKind::kRamp, 0.0, 30.0, 0.0, 5.0, 0.0},
                            {SegmentKind::kHold, 30.0, 120.0, 5.0, 5.0, 0.0},
                            {SegmentKind::kRamp, 120.0, 150.0, 5.0, 0.0, 0.0},
                            {SegmentKind::kHold, 150.0, 280.0, 0.0, 0.0, 0.0}};
  CaseSpec mirrored = spec;
  for (ScheduleSegment& s : mirrored.schedule.segments) {
    s.delta_start_deg = -s.delta_start_deg;
    s.delta_end_deg = -s.delta_end_deg;
  }
  run::Level2Run a(spec);
  run::Level2Run b(mirrored);
  const std::vector<flow::StepRecord> ha = run_to_end(a);
  const std::vector<flow::StepRecord> hb = run_to_end(b);
  // To round-off: the interpolation weights of phi and -phi come from different segments.
  for (std::size_t n = 0; n < ha.size(); ++n) {
    EXPECT_NEAR(ha[n].phi_deg, -hb[n].phi_deg, 1e-9) << "step " << n;
    EXPECT_NEAR(ha[n].Cl, -hb[n].Cl, 1e-12) << "step " << n;
  }
  EXPECT_NEAR(ha.back().phi_deg, 10.0, 0.5) << "port branch";
  EXPECT_NEAR(hb.back().phi_deg, -10.0, 0.5) << "starboard branch";
}

}  // namespace
}  // namespace rollsim
