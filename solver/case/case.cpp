// SPDX-License-Identifier: MIT
// validate(CaseSpec): every range of a case, each error naming the field's case path.
#include "case/case.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "core/state.hpp"
#include "dynamics/level2.hpp"
#include "flux/jst.hpp"
#include "flux/muscl.hpp"
#include "flux/roe.hpp"
#include "grid/grid_spec.hpp"

namespace rollsim {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& problem) {
  throw std::invalid_argument(path + ": " + problem);
}

// The shortest text that reads back as the same double: "-1", "0.1", "1e-12".
std::string show(double value) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof text, value);
  return std::string(text, result.ptr);
}

// An interval of allowed values: every number of a case has both ends (schema/case.schema.json).
struct Range {
  double lo;
  double hi;
  bool lo_open;
  bool hi_open;
};

constexpr Range closed_interval(double lo, double hi) { return {lo, hi, false, false}; }
constexpr Range open_interval(double lo, double hi) { return {lo, hi, true, true}; }
constexpr Range left_open_interval(double lo, double hi) { return {lo, hi, true, false}; }

// NaN is caught before any ordered comparison: that would raise FE_INVALID under FP traps.
// Infinity is refused too: JSON cannot carry it, so a case holding it would not round-trip.
void check_finite(const std::string& path, double value) {
  if (std::isnan(value)) fail(path, "is not a number");
  if (std::isinf(value)) fail(path, show(value) + " is not finite");
}

void check(const std::string& path, double value, Range r) {
  check_finite(path, value);
  const bool low = r.lo_open ? value <= r.lo : value < r.lo;
  const bool high = r.hi_open ? value >= r.hi : value > r.hi;
  if (!low && !high) return;
  fail(path,
       show(value) + " is not in " + (r.lo_open ? "(" : "[") + show(r.lo) + ", " + show(r.hi) +
           (r.hi_open ? ")" : "]"));
}

void check_at_least(const std::string& path, int value, int lo) {
  if (value < lo) fail(path, std::to_string(value) + " is below " + std::to_string(lo));
}

// An upper bound checked after the key's lower one, which keeps its own message.
void check_at_most(const std::string& path, int value, int hi) {
  if (value > hi) fail(path, std::to_string(value) + " is above " + std::to_string(hi));
}
void check_at_most(const std::string& path, double value, double hi) {
  if (value > hi) fail(path, show(value) + " is above " + show(hi));
}

void check_in(const std::string& path, int value, int lo, int hi) {
  if (value < lo || value > hi) {
    fail(path,
         std::to_string(value) + " is not in [" + std::to_string(lo) + ", " + std::to_string(hi) +
             "]");
  }
}

// Runs a component's own validate() and relabels the path in its message with the case's, so
// that the rule stays in one place and the message names what the user wrote.
template <class Check>
void relabel(Check check,
             std::initializer_list<std::pair<std::string_view, std::string_view>> paths) {
  try {
    check();
  } catch (const std::invalid_argument& e) {
    const std::string_view what = e.what();
    for (const auto& [from, to] : paths) {
      if (what.starts_with(from)) {
        throw std::invalid_argument(std::string(to) + std::string(what.substr(from.size())));
      }
    }
    throw;
  }
}

void validate_grid(const GridSettings& g) {
  grid::GridSpec spec = grid::grid_preset(g.preset);  // its message names grid.preset
  check_finite("grid.farfield_upstream", g.farfield_upstream);
  check_finite("grid.wake_length", g.wake_length);
  spec.farfield_upstream = g.farfield_upstream;
  spec.wake_length = g.wake_length;
  // With the preset's dims this can only fail on the two lengths, which it names by their case
  // paths; so a failure after set_dims below is the dims'.
  grid::validate(spec);
  check_at_most("grid.farfield_upstream", g.farfield_upstream, 100.0);
  check_at_most("grid.wake_length", g.wake_length, 100.0);
  if (!g.dims) return;
  const auto [ni, nj, nk] = *g.dims;
  for (int n = 0; n < 3; ++n) {
    check_at_most("grid.dims[" + std::to_string(n) + "]", (*g.dims)[n], kMaxGridDim);
  }
  // Each dimension within its bound can still make a grid beyond any machine's memory.
  const std::int64_t points = std::int64_t{ni} * nj * nk;
  if (points > kMaxGridPoints) {
    fail("grid.dims",
         std::to_string(points) + " points is above " + std::to_string(kMaxGridPoints));
  }
  grid::set_dims(spec, ni, nj, nk);
  relabel([&] { grid::validate(spec); },
          {{"grid.ni_wing: ", "grid.dims[0]: ni_wing "},
           {"grid.ni: ", "grid.dims[0]: "},
           {"grid.nj: ", "grid.dims[1]: "},
           {"grid.nk: ", "grid.dims[2]: "}});
}

void validate_flow(const FlowSettings& f) {
  check("flow.mach", f.mach, open_interval(0.0, 1.0));
  check("flow.alpha_deg", f.alpha_deg, closed_interval(-45.0, 45.0));
  relabel([&] { validate(Gas{f.gamma}); }, {{"gas.gamma", "flow.gamma"}});
}

void validate_multigrid(const MultigridSettings& m, const std::string& path) {
  check_in(path + ".levels", m.levels, 1, 6);
  check_at_least(path + ".pre_sweeps", m.pre_sweeps, 1);
  check_at_most(path + ".pre_sweeps", m.pre_sweeps, 20);
  check_at_least(path + ".post_sweeps", m.post_sweeps, 0);
  check_at_most(path + ".post_sweeps", m.post_sweeps, 20);
  check(path + ".coarse_vis2", m.coarse_vis2, closed_interval(0.0, 10.0));
}

void validate_numerics(const NumericsSettings& n) {
  const Dissipation& d = n.dissipation;
  check_finite("numerics.dissipation.vis2", d.vis2);
  check_finite("numerics.dissipation.vis4", d.vis4);
  flux::from_vis(d.vis2, d.vis4);  // the scheme's own rule; its message names the case path
  check_at_most("numerics.dissipation.vis2", d.vis2, 10.0);
  check_at_most("numerics.dissipation.vis4", d.vis4, 100.0);

  const UpwindSettings& u = n.upwind;
  check_finite("numerics.upwind.entropy_fix", u.entropy_fix);
  check_finite("numerics.upwind.muscl_kappa", u.muscl_kappa);
  check_finite("numerics.upwind.limiter_epsilon", u.limiter_epsilon);
  relabel([&] { flux::validate(flux::RoeCoeffs{u.entropy_fix}); },
          {{"numerics.roe.entropy_fix", "numerics.upwind.entropy_fix"}});
  relabel(
      [&] {
        flux::validate(flux::MusclCoeffs{u.limiter_epsilon, u.muscl_kappa});
      },
      {{"numerics.muscl.kappa", "numerics.upwind.muscl_kappa"},
       {"numerics.muscl.epsilon", "numerics.upwind.limiter_epsilon"}});
  check_at_most("numerics.upwind.limiter_epsilon", u.limiter_epsilon, 1.0);

  check("numerics.matrix.acoustic_floor", n.matrix.acoustic_floor, closed_interval(0.0, 1.0));
  check("numerics.matrix.convective_floor", n.matrix.convective_floor, closed_interval(0.0, 1.0));
  check("numerics.cfl", n.cfl, left_open_interval(0.0, 20.0));
  check_finite("numerics.smoothing", n.smoothing);
  if (n.smoothing != -1.0 && !(n.smoothing >= 0.0 && n.smoothing <= 10.0)) {
    fail("numerics.smoothing", show(n.smoothing) + " is neither -1 (auto) nor in [0, 10]");
  }
  check("numerics.lu_sgs.cfl", n.lu_sgs.cfl, left_open_interval(0.0, 1e12));
  check("numerics.lu_sgs.omega", n.lu_sgs.omega, closed_interval(1.0, 4.0));

  validate_multigrid(n.multigrid, "numerics.multigrid");
}

void validate_steady(const SteadySettings& s) {
  check("steady.phi_deg", s.phi_deg, closed_interval(-90.0, 90.0));
  check("steady.delta_deg", s.delta_deg, closed_interval(-10.0, 10.0));
  check_in("steady.max_cycles", s.max_cycles, 1, 100000);
  check("steady.residual_drop", s.residual_drop, left_open_interval(0.0, 16.0));
  if (s.restart_from) {
    check_at_least("steady.restart_from.run", s.restart_from->run, 1);
    const std::string& sha = s.restart_from->sha256;
    if (!sha.empty() &&
        (sha.size() != 64 || sha.find_first_not_of("0123456789abcdef") != std::string::npos)) {
      fail("steady.restart_from.sha256", "'" + sha + "' is not 64 lower-case hex digits");
    }
  }
}

void validate_time(const TimeSettings& t) {
  check("time.dtau", t.dtau, closed_interval(1e-3, 10.0));
  check("time.tau_end", t.tau_end, closed_interval(0.5, 1e5));
  // The ranges alone allow 1e8 steps (or none): the count is what a run costs.
  const long long steps = physical_steps(t);
  if (steps < 1 || steps > kMaxPhysicalSteps) {
    fail("time.tau_end",
         show(t.tau_end) + " with time.dtau " + show(t.dtau) + " gives " + std::to_string(steps) +
             " physical steps, not 1 to " + std::to_string(kMaxPhysicalSteps));
  }
  check_in("time.inner_max_cycles", t.inner_max_cycles, 1, 1000);
  check("time.inner_residual_drop", t.inner_residual_drop, left_open_interval(0.0, 16.0));
  check("time.inner_cl_change", t.inner_cl_change, closed_interval(0.0, 1.0));
  check_in("time.inner_anderson_depth", t.inner_anderson_depth, 0, 20);
  if (t.inner_multigrid) validate_multigrid(*t.inner_multigrid, "time.inner_multigrid");
}

void validate_motion(const MotionSettings& m) {
  check("motion.phi0_deg", m.phi0_deg, closed_interval(-90.0, 90.0));
  check("motion.dphi0_dtau", m.dphi0_dtau, closed_interval(-10.0, 10.0));
  check("motion.inertia", m.inertia, left_open_interval(0.0, 1e6));
  check("motion.rho_inf", m.rho_inf, left_open_interval(0.0, 100.0));
  check("motion.s_ref", m.s_ref, left_open_interval(0.0, 1e4));
  check("motion.l_ref", m.l_ref, left_open_interval(0.0, 1e3));
  check("motion.amplitude_deg", m.amplitude_deg, closed_interval(-90.0, 90.0));
  check("motion.reduced_frequency", m.reduced_frequency, closed_interval(0.0, 100.0));
}

// Segments tile [0, tau_end of the last] without gaps or overlaps, in order.
void validate_segments(const std::vector<ScheduleSegment>& segments) {
  if (segments.empty()) fail("schedule.segments", "a custom schedule needs at least one segment");
  for (std::size_t n = 0; n < segments.size(); ++n) {
    const ScheduleSegment& s = segments[n];
    const std::string path = "schedule.segments[" + std::to_string(n) + "].";
    check_finite(path + "tau_start", s.tau_start);
    check_finite(path + "tau_end", s.tau_end);
    if (n == 0 && s.tau_start != 0.0) {
      fail(path + "tau_start", show(s.tau_start) + " is not 0: the first segment starts at 0");
    }
    if (n > 0 && s.tau_start != segments[n - 1].tau_end) {
      fail(path + "tau_start",
           show(s.tau_start) + " is not the previous segment's tau_end " +
               show(segments[n - 1].tau_end) + ": segments are contiguous");
    }
    if (!(s.tau_end > s.tau_start)) {
      fail(path + "tau_end", show(s.tau_end) + " is not above tau_start " + show(s.tau_start));
    }
    check_at_most(path + "tau_end", s.tau_end, kMaxScheduleTau);
    check(path + "delta_start_deg", s.delta_start_deg, closed_interval(-10.0, 10.0));
    check(path + "delta_end_deg", s.delta_end_deg, closed_interval(-10.0, 10.0));
    check(path + "amplitude_deg", s.amplitude_deg, closed_interval(-10.0, 10.0));
  }
}

void validate_schedule(const ScheduleSettings& s) {
  if (s.preset != "paper" && s.preset != "none" && s.preset != "custom") {
    fail("schedule.preset", "'" + s.preset + "' is not one of paper, none, custom");
  }
  check("schedule.bump_amplitude", s.bump_amplitude, closed_interval(0.0, 10.0));
  if (s.preset == "custom") {
    validate_segments(s.segments);
  } else if (!s.segments.empty()) {
    fail("schedule.segments", "must be empty unless preset is custom (it is " + s.preset + ")");
  }
}

void validate_output(const OutputSettings& o) {
  check_in("output.checkpoint_every", o.checkpoint_every, 1, kMaxPhysicalSteps);
  check_in("output.progress_every", o.progress_every, 1, kMaxPhysicalSteps);
  for (std::size_t n = 0; n < o.snapshot_tau.size(); ++n) {
    const std::string path = "output.snapshot_tau[" + std::to_string(n) + "]";
    check(path, o.snapshot_tau[n], closed_interval(0.0, kMaxScheduleTau));
    if (n > 0 && !(o.snapshot_tau[n] > o.snapshot_tau[n - 1])) {
      fail(path,
           show(o.snapshot_tau[n]) + " is not above the one before, " +
               show(o.snapshot_tau[n - 1]) + ": snapshot times ascend");
    }
  }
}

void validate_model(const ModelSettings& m, const FlowSettings& flow) {
  check_at_least("model.database", m.database, 0);
  check("model.hysteresis_tolerance", m.hysteresis_tolerance, closed_interval(0.0, 1.0));
  const bool level2 = m.engine == EngineKind::kLevel2 || m.engine == EngineKind::kLevel2Hysteresis;
  if (!m.table) {
    if (level2) fail("model.table", "the level-2 engines need a table (a database's table.json)");
    return;
  }
  dynamics::validate_table(*m.table);
  // The table holds one angle of attack and Mach number: a case at others would silently read
  // the coefficients of another flow.
  if (m.table->alpha_deg != flow.alpha_deg) {
    fail("model.table.alpha_deg",
         show(m.table->alpha_deg) + " is not flow.alpha_deg " + show(flow.alpha_deg));
  }
  if (m.table->mach != flow.mach) {
    fail("model.table.mach", show(m.table->mach) + " is not flow.mach " + show(flow.mach));
  }
}

void validate_database(const DatabaseSettings& d) {
  check("database.phi_min_deg", d.phi_min_deg, closed_interval(-90.0, 90.0));
  check("database.phi_max_deg", d.phi_max_deg, closed_interval(-90.0, 90.0));
  if (!(d.phi_max_deg > d.phi_min_deg)) {
    fail("database.phi_max_deg",
         show(d.phi_max_deg) + " is not above phi_min_deg " + show(d.phi_min_deg));
  }
  check("database.phi_step_deg", d.phi_step_deg, closed_interval(0.25, 180.0));
  const double intervals = (d.phi_max_deg - d.phi_min_deg) / d.phi_step_deg;
  if (std::abs(intervals - std::round(intervals)) > 1e-9 * intervals || intervals > 360.0 ||
      std::round(intervals) < 1.0) {
    fail("database.phi_step_deg",
         show(d.phi_step_deg) + " does not divide phi_max_deg - phi_min_deg into 1 to 360 steps");
  }
  if (d.delta_deg.empty()) fail("database.delta_deg", "needs at least the deflection 0");
  bool has_zero = false;
  for (std::size_t n = 0; n < d.delta_deg.size(); ++n) {
    const std::string path = "database.delta_deg[" + std::to_string(n) + "]";
    check(path, d.delta_deg[n], closed_interval(-10.0, 10.0));
    has_zero = has_zero || d.delta_deg[n] == 0.0;
    for (std::size_t m = 0; m < n; ++m) {
      if (d.delta_deg[m] == d.delta_deg[n]) fail(path, show(d.delta_deg[n]) + " is listed twice");
    }
  }
  if (!has_zero) fail("database.delta_deg", "must include 0 (the table's C_l is at delta = 0)");
  check("database.damping_amplitude_deg", d.damping_amplitude_deg, left_open_interval(0.0, 30.0));
  check("database.damping_reduced_frequency",
        d.damping_reduced_frequency,
        left_open_interval(0.0, 10.0));
  check_in("database.damping_periods", d.damping_periods, 2, 100);
}

}  // namespace

void validate(const CaseSpec& spec) {
  validate_grid(spec.grid);
  validate_flow(spec.flow);
  validate_numerics(spec.numerics);
  validate_steady(spec.steady);
  validate_time(spec.time);
  validate_motion(spec.motion);
  validate_schedule(spec.schedule);
  validate_output(spec.output);
  validate_model(spec.model, spec.flow);
  validate_database(spec.database);
}

long long physical_steps(const TimeSettings& time) {
  return std::llround(time.tau_end / time.dtau);
}

NumericsSettings inner_numerics(const CaseSpec& spec) {
  NumericsSettings n = spec.numerics;
  if (spec.time.inner_multigrid) n.multigrid = *spec.time.inner_multigrid;
  return n;
}

}  // namespace rollsim
