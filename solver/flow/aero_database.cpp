// SPDX-License-Identifier: MIT
#include "flow/aero_database.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <numbers>
#include <ranges>
#include <stdexcept>
#include <utility>

#include "dynamics/roll.hpp"
#include "flow/simulation.hpp"
#include "flow/steady.hpp"

namespace rollsim::flow {
namespace {

// A sine resolved by fewer time steps than this is not a forced oscillation worth fitting.
constexpr double kMinStepsPerPeriod = 8.0;

__attribute__((format(printf, 1, 2))) std::string format(const char* fmt, ...) {
  va_list args;
  va_start(args, fmt);
  va_list again;
  va_copy(again, args);
  std::string text(std::vsnprintf(nullptr, 0, fmt, args), '\0');
  va_end(args);
  std::vsnprintf(text.data(), text.size() + 1, fmt, again);
  va_end(again);
  return text;
}

double radians_of(double deg) { return deg * std::numbers::pi / 180.0; }

double damping_period(const DatabaseSettings& d) {
  return 2.0 * std::numbers::pi / d.damping_reduced_frequency;
}

const char* sweep_name(bool up) { return up ? "up" : "down"; }

const DatabasePoint& point_at(const AeroDatabase& db, bool up, double delta_deg, double phi_deg) {
  for (const DatabasePoint& p : db.points) {
    if (p.up == up && p.delta_deg == delta_deg && p.phi_deg == phi_deg) return p;
  }
  throw std::invalid_argument(
      format("table_of: the database has no point of the %s sweep at "
             "phi %g deg, delta %g deg",
             sweep_name(up),
             phi_deg,
             delta_deg));
}

dynamics::TableBranch branch_of(const AeroDatabase& db, bool up) {
  dynamics::TableBranch b;
  for (double phi : db.phi_deg) {
    const double cl0 = point_at(db, up, 0.0, phi).forces.Cl();
    double moment = 0.0;
    double inertia = 0.0;
    for (double delta : db.delta_deg) {
      if (delta == 0.0) continue;
      const double d = radians_of(delta);
      moment += d * (point_at(db, up, delta, phi).forces.Cl() - cl0);
      inertia += d * d;
    }
    b.cl.push_back(cl0);
    b.cl_delta.push_back(inertia > 0.0 ? moment / inertia : 0.0);
  }
  return b;
}

// The least-squares fit C_l = c0 + c_phi phi + C_lp p over the rows from tau = t0 on.
RollDamping fit_damping(const std::vector<StepRecord>& history, double t0, double K) {
  std::vector<const StepRecord*> rows;
  for (const StepRecord& r : history) {
    if (r.tau >= t0) rows.push_back(&r);
  }
  const int n = static_cast<int>(rows.size());
  Eigen::MatrixXd A(n, 3);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) {
    A(i, 0) = 1.0;
    A(i, 1) = radians_of(rows[i]->phi_deg);
    A(i, 2) = rows[i]->dphi_dtau;
    y[i] = rows[i]->Cl;
  }
  const Eigen::Vector3d c = A.colPivHouseholderQr().solve(y);
  const double mean = y.mean();
  const double total = (y.array() - mean).square().sum();
  const double residual = (A * c - y).squaredNorm();
  RollDamping d;
  d.cl0 = c[0];
  d.cl_phi = c[1];
  d.clp = c[2];
  d.r_squared = total > 0.0 ? 1.0 - residual / total : 1.0;
  d.samples = n;
  const double sigma = -K * d.clp / 2.0;
  const double omega2 = -K * d.cl_phi - sigma * sigma;
  if (omega2 > 0.0) d.predicted_frequency = std::sqrt(omega2);
  return d;
}

// A level-3 run of `spec` to its end; progress sees every tenth output.progress_every-th cycle
// of its steady start and every output.progress_every-th step.
std::vector<StepRecord> run_to_end(const CaseSpec& spec,
                                   const char* label,
                                   const ProgressLines& progress) {
  const int every = spec.output.progress_every;
  Simulation sim = Simulation::start(spec, std::nullopt, [&](const CycleRecord& r) {
    if (progress && (r.cycle == 1 || r.cycle % (10 * every) == 0)) {
      progress(format("  %s: steady start cycle %4d/%d  residual %.3e  Cl %+.4e",
                      label,
                      r.cycle,
                      spec.steady.max_cycles,
                      r.residual,
                      r.Cl));
    }
  });
  while (!sim.finished()) {
    const StepRecord& r = sim.physical_step();
    if (progress && (r.step % every == 0 || sim.finished())) {
      progress(format("  %s: step %4d/%d  tau %7.2f  phi %+8.3f deg  Cl %+.4e  inner %2d",
                      label,
                      r.step,
                      sim.steps_total(),
                      r.tau,
                      r.phi_deg,
                      r.Cl,
                      r.inner_cycles));
    }
  }
  return sim.state().history;
}

// The case of a damping run: delta = 0 throughout, database.damping_periods of the forced
// oscillation long.
CaseSpec damping_run_case(const CaseSpec& spec) {
  CaseSpec run = spec;
  run.schedule.preset = "none";
  run.schedule.segments.clear();
  run.time.tau_end = spec.database.damping_periods * damping_period(spec.database);
  run.motion.dphi0_dtau = 0.0;
  return run;
}

}  // namespace

std::vector<double> database_phi_deg(const DatabaseSettings& d) {
  const int intervals =
      static_cast<int>(std::lround((d.phi_max_deg - d.phi_min_deg) / d.phi_step_deg));
  std::vector<double> phi;
  // Each from phi_min, not by accumulating steps, and the last phi_max itself: the angles have
  // no drift, and the ends are the settings' numbers.
  for (int i = 0; i < intervals; ++i) {
    phi.push_back(d.phi_min_deg + i * (d.phi_max_deg - d.phi_min_deg) / intervals);
  }
  phi.push_back(d.phi_max_deg);
  return phi;
}

dynamics::AeroTable table_of(const AeroDatabase& db) {
  if (!db.damping) throw std::invalid_argument("table_of: the database has no roll damping");
  dynamics::AeroTable t;
  t.alpha_deg = db.alpha_deg;
  t.mach = db.mach;
  t.phi_deg = db.phi_deg;
  t.up = branch_of(db, true);
  t.down = branch_of(db, false);
  t.clp = db.damping->clp;
  return t;
}

DatabaseBuilder::DatabaseBuilder(const CaseSpec& spec) : DatabaseBuilder(spec, State{}) {}

DatabaseBuilder::DatabaseBuilder(const CaseSpec& spec, State state)
    : spec_(spec), state_(std::move(state)) {
  validate(spec_);
  const DatabaseSettings& d = spec_.database;
  const double steps_per_period = damping_period(d) / spec_.time.dtau;
  if (steps_per_period < kMinStepsPerPeriod) {
    throw std::invalid_argument(
        format("database.damping_reduced_frequency: %g leaves %.3g time "
               "steps of time.dtau %g per period, fewer than %g",
               d.damping_reduced_frequency,
               steps_per_period,
               spec_.time.dtau,
               kMinStepsPerPeriod));
  }
  phi_deg_ = database_phi_deg(d);
  for (double delta : d.delta_deg) {
    for (double phi : phi_deg_) plan_.push_back({true, delta, phi});
    for (double phi : phi_deg_ | std::views::reverse) plan_.push_back({false, delta, phi});
  }
}

DatabaseBuilder DatabaseBuilder::resume(const CaseSpec& spec, State state) {
  DatabaseBuilder b(spec, std::move(state));
  const State& s = b.state_;
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("database resume: " + what);
  };
  if (s.points.size() > b.plan_.size()) {
    fail(format("the state holds %zu points, this case %zu", s.points.size(), b.plan_.size()));
  }
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    const DatabasePoint& p = s.points[i];
    const PointKey& k = b.plan_[i];
    if (p.up != k.up || p.delta_deg != k.delta_deg || p.phi_deg != k.phi_deg) {
      fail(
          format("point %zu is the %s sweep at phi %g deg, delta %g deg; this case's item %zu "
                 "is the %s sweep at phi %g deg, delta %g deg",
                 i,
                 sweep_name(p.up),
                 p.phi_deg,
                 p.delta_deg,
                 i,
                 sweep_name(k.up),
                 k.phi_deg,
                 k.delta_deg));
    }
  }
  if (s.damping && s.points.size() != b.plan_.size()) fail("the damping precedes the last point");
  const std::size_t next = s.points.size();
  const bool sweep_start =
      next == b.plan_.size() || (b.plan_[next].up && b.plan_[next].phi_deg == b.phi_deg_.front());
  if (sweep_start != (s.restart.size() == 0)) {
    fail(sweep_start ? "the state carries a restart solution where a deflection starts afresh"
                     : "the state lacks the restart solution of its sweep");
  }
  return b;
}

int DatabaseBuilder::items_done() const {
  return static_cast<int>(state_.points.size()) + (state_.damping ? 1 : 0);
}

void DatabaseBuilder::next(const ProgressLines& progress) {
  if (finished()) throw std::logic_error("database: every item is done");
  const std::size_t i = state_.points.size();
  if (i < plan_.size()) {
    solve_point(plan_[i], progress);
  } else {
    state_.damping = identify_damping(progress);
  }
}

void DatabaseBuilder::solve_point(const PointKey& key, const ProgressLines& progress) {
  if (!key.up && key.phi_deg == phi_deg_.back()) {
    DatabasePoint p = state_.points.back();
    p.up = false;
    state_.points.push_back(std::move(p));
    if (progress) progress("  the down sweep starts at the up sweep's solution");
    return;
  }
  CaseSpec s = spec_;
  s.steady.phi_deg = key.phi_deg;
  s.steady.delta_deg = key.delta_deg;
  SteadySolver solver(s);
  if (state_.restart.size() != 0) solver.set_state(state_.restart);
  const int every = 10 * spec_.output.progress_every;
  const SteadyOutcome out = solver.solve([&](const CycleRecord& r) {
    if (progress && (r.cycle == 1 || r.cycle % every == 0)) {
      progress(format("  cycle %4d/%d  residual %.3e  Cl %+.4e",
                      r.cycle,
                      s.steady.max_cycles,
                      r.residual,
                      r.Cl));
    }
  });
  const VortexBreakdown b = solver.breakdown();
  state_.points.push_back({key.up,
                           key.delta_deg,
                           key.phi_deg,
                           out.forces,
                           out.cycles,
                           out.residual_drop_orders,
                           out.converged,
                           b.port.criteria,
                           b.starboard.criteria});
  // The down sweep's end: the next deflection's up sweep starts from the free stream.
  const bool deflection_done = !key.up && key.phi_deg == phi_deg_.front();
  state_.restart = deflection_done ? Array3<Cons>{} : solver.state();
}

RollDamping DatabaseBuilder::identify_damping(const ProgressLines& progress) const {
  const DatabaseSettings& d = spec_.database;
  const double K = dynamics::roll_constant(spec_.motion);

  CaseSpec forced = damping_run_case(spec_);
  forced.motion.coupling = CouplingKind::kPrescribed;
  forced.motion.phi0_deg = 0.0;
  forced.motion.amplitude_deg = d.damping_amplitude_deg;
  forced.motion.reduced_frequency = d.damping_reduced_frequency;
  RollDamping damping = fit_damping(run_to_end(forced, "forced", progress), damping_period(d), K);
  if (!d.damping_free_decay) return damping;

  CaseSpec released = damping_run_case(spec_);
  released.motion.coupling = CouplingKind::kTrapezoidal;
  released.motion.phi0_deg = d.damping_amplitude_deg;
  const std::vector<StepRecord> decay = run_to_end(released, "free decay", progress);
  dynamics::EquilibriumSettings fit;
  fit.end_window = released.time.tau_end;  // the whole run
  fit.min_samples = 6;                     // the fit's five parameters and one more
  const dynamics::Outcome end = dynamics::classify_equilibria(decay, {}, fit).back();
  if (end.fit) {
    damping.free_decay_fit = end.fit;
    damping.clp_free_decay = -2.0 * end.fit->damping / K;
  }
  return damping;
}

AeroDatabase DatabaseBuilder::result() const {
  return {spec_.flow.alpha_deg,
          spec_.flow.mach,
          phi_deg_,
          spec_.database.delta_deg,
          state_.points,
          state_.damping};
}

}  // namespace rollsim::flow
