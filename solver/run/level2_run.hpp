// SPDX-License-Identifier: MIT
// A level-2 run (testcase.md 8): the roll equation phi'' = K C_l with C_l from the case's
// coefficient table (model.table), integrated by Heun's second-order Runge-Kutta scheme in steps
// of time.dtau under the case's schedule, from rest at motion.phi0_deg (motion.dphi0_dtau). The
// engine level2 reads one sweep of the table; level2-hysteresis carries one branch relay per
// hysteresis loop, kept in the state (and so in every checkpoint). The history has the level-3
// format; the level-2 model has no lift, drag or yaw, no inner iterations and no breakdown
// positions, so those columns are 0 (null for breakdown).
#pragma once

#include <string>
#include <vector>

#include "dynamics/level2.hpp"
#include "dynamics/schedule.hpp"
#include "run/run_loop.hpp"

namespace rollsim::run {

class Level2Run final : public SteppedRun {
 public:
  // From rest at the case's initial attitude.
  explicit Level2Run(const CaseSpec& spec);
  // Continued from a checkpoint's state (its branches are checked against the table's loops).
  Level2Run(const CaseSpec& spec, flow::SimulationState state);

  const flow::StepRecord& physical_step() override;
  const flow::SimulationState& state() const override { return state_; }
  const CaseSpec& spec() const override { return spec_; }
  int steps_total() const override { return steps_total_; }
  std::string describe() const override;
  void write_snapshot(const std::string&) const override {}
  nlohmann::json cost_figures() const override { return nlohmann::json::object(); }
  bool write_steady_solution(const std::string&) const override { return false; }

 private:
  std::vector<dynamics::Sweep> branches() const;
  flow::StepRecord record(int step, const dynamics::RollState& q) const;

  CaseSpec spec_;
  dynamics::Level2Model model_;
  dynamics::Schedule schedule_;
  int steps_total_;
  flow::SimulationState state_;
};

}  // namespace rollsim::run
