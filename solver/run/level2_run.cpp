// SPDX-License-Identifier: MIT
#include "run/level2_run.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "dynamics/roll.hpp"

namespace rollsim::run {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

dynamics::Level2Model model_of(const CaseSpec& spec) {
  if (!spec.model.table) throw std::invalid_argument("model.table: a level-2 run needs a table");
  return dynamics::Level2Model(*spec.model.table,
                               spec.model.engine == EngineKind::kLevel2Hysteresis,
                               spec.model.table_branch,
                               spec.model.hysteresis_tolerance,
                               dynamics::roll_constant(spec.motion));
}

int steps_of(const TimeSettings& time) { return static_cast<int>(physical_steps(time)); }

}  // namespace

Level2Run::Level2Run(const CaseSpec& spec)
    : spec_(spec),
      model_(model_of(spec)),
      schedule_(spec.schedule),
      steps_total_(steps_of(spec.time)) {
  const dynamics::RollState q = dynamics::initial_state(spec.motion);
  for (dynamics::Sweep b : model_.initial_branches(q.phi)) {
    state_.branches.push_back(b == dynamics::Sweep::kDown ? 1 : 0);
  }
  state_.roll = dynamics::start_history(q, 0.0);
  state_.history.push_back(record(0, q));
  state_.roll.cl = state_.history.back().Cl;
}

Level2Run::Level2Run(const CaseSpec& spec, flow::SimulationState state)
    : spec_(spec),
      model_(model_of(spec)),
      schedule_(spec.schedule),
      steps_total_(steps_of(spec.time)),
      state_(std::move(state)) {
  if (state_.branches.size() != model_.loops().size()) {
    throw std::invalid_argument("checkpoint: " + std::to_string(state_.branches.size()) +
                                " branch states for a table with " +
                                std::to_string(model_.loops().size()) + " hysteresis loops");
  }
  if (state_.history.size() != static_cast<std::size_t>(state_.step) + 1) {
    throw std::invalid_argument("checkpoint: the history does not end at its step");
  }
}

std::vector<dynamics::Sweep> Level2Run::branches() const {
  std::vector<dynamics::Sweep> out;
  for (int b : state_.branches) {
    out.push_back(b == 1 ? dynamics::Sweep::kDown : dynamics::Sweep::kUp);
  }
  return out;
}

flow::StepRecord Level2Run::record(int step, const dynamics::RollState& q) const {
  flow::StepRecord r;
  r.step = step;
  r.tau = step * spec_.time.dtau;
  r.phi_deg = q.phi / kDeg;
  r.dphi_dtau = q.rate;
  r.delta_deg = schedule_.delta_deg(r.tau);
  r.Cl = model_.cl(q.phi, q.rate, r.delta_deg * kDeg, branches());
  return r;
}

const flow::StepRecord& Level2Run::physical_step() {
  const double dtau = spec_.time.dtau;
  const double tau = state_.step * dtau;
  const auto delta_rad = [this](double t) { return schedule_.delta_deg(t) * kDeg; };
  const dynamics::RollState q =
      dynamics::rk2_step(model_, state_.roll.state, tau, dtau, branches(), delta_rad);
  // The relays switch on the accepted state: within a step the branch is held.
  const std::vector<dynamics::Sweep> next = model_.updated_branches(branches(), q.phi);
  for (std::size_t n = 0; n < next.size(); ++n) {
    state_.branches[n] = next[n] == dynamics::Sweep::kDown ? 1 : 0;
  }
  ++state_.step;
  state_.history.push_back(record(state_.step, q));
  state_.roll = dynamics::advance(state_.roll, q, state_.history.back().Cl);
  return state_.history.back();
}

std::string Level2Run::describe() const {
  const dynamics::AeroTable& t = *spec_.model.table;
  char line[200];
  std::snprintf(
      line,
      sizeof line,
      "%s, table of %zu roll angles [%g, %g] deg, C_lp %g, %zu hysteresis loops",
      spec_.model.engine == EngineKind::kLevel2Hysteresis ? "level 2 with hysteresis" : "level 2",
      t.phi_deg.size(),
      t.phi_deg.front(),
      t.phi_deg.back(),
      t.clp,
      model_.loops().size());
  return line;
}

}  // namespace rollsim::run
