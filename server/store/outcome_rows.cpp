// SPDX-License-Identifier: MIT
#include "store/outcome_rows.hpp"

#include "dynamics/equilibrium.hpp"
#include "dynamics/schedule.hpp"

namespace rollsim::server {
namespace {

OutcomeRow row_of(const dynamics::Outcome& o, int steps_at_inner_max_cycles) {
  OutcomeRow r;
  r.kind = dynamics::to_string(o.kind);
  if (o.segment >= 0) r.segment = o.segment;
  r.tau_start = o.tau_start;
  r.tau_end = o.tau_end;
  r.delta_deg = o.delta_deg;
  r.classification = dynamics::to_string(o.classification);
  r.branch = dynamics::to_string(o.branch);
  r.phi_eq_deg = o.phi_eq_deg;
  r.breakdown_port_x = o.breakdown_port_x;
  r.breakdown_starboard_x = o.breakdown_starboard_x;
  r.figures = {{"samples", o.samples},
               {"amplitude_deg", o.amplitude_deg},
               {"max_rate", o.max_rate},
               {"steps_at_inner_max_cycles", steps_at_inner_max_cycles}};
  if (o.fit) {
    const dynamics::DampedFit& f = *o.fit;
    r.figures["fit"] = {{"phi_eq_deg", f.phi_eq_deg},
                        {"amplitude_deg", f.amplitude_deg},
                        {"frequency", f.frequency},
                        {"damping", f.damping},
                        {"phase", f.phase},
                        {"r_squared", f.r_squared},
                        {"phi_eq_stderr", f.phi_eq_stderr},
                        {"damping_stderr", f.damping_stderr},
                        {"rms_residual_deg", f.rms_residual_deg},
                        {"iterations", f.iterations}};
  }
  r.rule = o.rule;
  return r;
}

}  // namespace

std::vector<OutcomeRow> classify_history(const CaseSpec& spec,
                                         const std::vector<flow::StepRecord>& history,
                                         const std::optional<std::string>& diverged) {
  const dynamics::Schedule schedule(spec.schedule);
  std::vector<OutcomeRow> rows;
  for (const dynamics::Outcome& o : dynamics::classify_equilibria(history, schedule.segments())) {
    if (diverged && o.kind == dynamics::OutcomeKind::kEnd) continue;
    // A window whose steps ran out of inner cycles rests on less converged flows.
    const int at_limit = flow::steps_at_inner_max_cycles(
        dynamics::records_in(history, o.tau_start, o.tau_end), spec.time.inner_max_cycles);
    rows.push_back(row_of(o, at_limit));
  }
  if (diverged) {
    OutcomeRow end;
    end.kind = "end";
    end.tau_start = history.empty() ? 0.0 : history.back().tau;
    end.tau_end = end.tau_start;
    end.delta_deg = history.empty() ? 0.0 : history.back().delta_deg;
    end.classification = "flow-diverged";
    end.branch = "unknown";
    end.figures = {{"samples", history.size()},
                   {"steps_at_inner_max_cycles",
                    flow::steps_at_inner_max_cycles(history, spec.time.inner_max_cycles)}};
    end.rule = "flow-diverged: " + *diverged;
    rows.push_back(std::move(end));
  }
  return rows;
}

}  // namespace rollsim::server
