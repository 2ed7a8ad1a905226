// SPDX-License-Identifier: MIT
// The level-2 roll model (testcase.md 8): table interpolation, hysteresis relays, Heun's RK2 and
// the static equilibria of the piecewise-linear table.
#include "dynamics/level2.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace rollsim::dynamics {
namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;
constexpr double kInf = std::numeric_limits<double>::infinity();

[[noreturn]] void fail(const std::string& field, const std::string& problem) {
  throw std::invalid_argument("model.table." + field + ": " + problem);
}

// The shortest text that reads back as the same double.
std::string show(double value) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof text, value);
  return std::string(text, result.ptr);
}

void check_finite(const std::string& field, const std::vector<double>& values) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) fail(field, "not finite at index " + std::to_string(i));
  }
}

void check_branch(const std::string& name, const TableBranch& branch, std::size_t nodes) {
  for (const auto& [field, values] :
       {std::pair{name + ".cl", &branch.cl}, std::pair{name + ".cl_delta", &branch.cl_delta}}) {
    if (values->size() != nodes) {
      fail(field,
           "has " + std::to_string(values->size()) + " values, phi_deg has " +
               std::to_string(nodes));
    }
    check_finite(field, *values);
  }
}

bool strictly_inside(const HysteresisLoop& loop, double phi_deg) {
  return loop.phi_low_deg < phi_deg && phi_deg < loop.phi_high_deg;
}

// A point of the piecewise-linear C_l(phi) + C_ldelta(phi) delta of one equilibrium branch. Two
// successive points at the same phi are a jump (the outward branch at phi = 0).
struct Point {
  double phi_deg;
  double value;
};

// dC_l / dphi [per rad] from a to b; +-inf across a jump.
double slope(const Point& a, const Point& b) {
  if (a.value == b.value) return 0.0;
  if (a.phi_deg == b.phi_deg) return b.value > a.value ? kInf : -kInf;
  return (b.value - a.value) / ((b.phi_deg - a.phi_deg) * kRadPerDeg);
}

std::vector<Point> branch_points(const AeroTable& table,
                                 EquilibriumBranch branch,
                                 double delta_rad,
                                 const std::vector<HysteresisLoop>& loops) {
  const auto value = [&](const TableBranch& sweep, double phi_deg) {
    const TableValue v = interpolate(table.phi_deg, sweep, phi_deg);
    return v.cl + v.cl_delta * delta_rad;
  };
  std::vector<Point> points;
  if (branch != EquilibriumBranch::kOutward) {
    const TableBranch& sweep = branch == EquilibriumBranch::kUp ? table.up : table.down;
    for (double phi : table.phi_deg) points.push_back({phi, value(sweep, phi)});
    return points;
  }
  // Outward: down below phi = 0, up from 0 on. It jumps at 0 only where the sweeps differ
  // there (0 inside a loop); differences below the tolerance would make spurious zeros.
  const bool jumps = std::any_of(
      loops.begin(), loops.end(), [](const auto& loop) { return strictly_inside(loop, 0.0); });
  for (double phi : table.phi_deg) {
    if (phi < 0.0) points.push_back({phi, value(table.down, phi)});
  }
  if (jumps && table.phi_deg.front() < 0.0 && table.phi_deg.back() >= 0.0) {
    points.push_back({0.0, value(table.down, 0.0)});
  }
  if (table.phi_deg.front() <= 0.0 && table.phi_deg.back() >= 0.0) {
    const Point up_at_zero{0.0, value(table.up, 0.0)};
    if (points.empty() || points.back().phi_deg != 0.0 || points.back().value != up_at_zero.value) {
      points.push_back(up_at_zero);
    }
  }
  for (double phi : table.phi_deg) {
    if (phi > 0.0) points.push_back({phi, value(table.up, phi)});
  }
  return points;
}

// The zeros of the polyline through `points`, as documented at static_equilibria.
void append_zeros(const std::vector<Point>& points,
                  EquilibriumBranch branch,
                  const std::vector<HysteresisLoop>& loops,
                  std::vector<StaticEquilibrium>& out) {
  const auto add = [&](double phi_deg, double slope_per_rad) {
    const bool branch_only = std::any_of(loops.begin(), loops.end(), [&](const auto& loop) {
      return strictly_inside(loop, phi_deg);
    });
    out.push_back({phi_deg, slope_per_rad, slope_per_rad < 0.0, branch, branch_only});
  };
  const std::size_t n = points.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Point& a = points[i];
    if (a.value == 0.0) {
      std::size_t j = i;
      while (j + 1 < n && points[j + 1].value == 0.0) ++j;
      const Point& left = points[i > 0 ? i - 1 : i];
      const Point& right = points[j + 1 < n ? j + 1 : j];
      const bool touches = left.value * right.value > 0.0;
      add(0.5 * (a.phi_deg + points[j].phi_deg), touches ? 0.0 : slope(left, right));
      i = j;
    } else if (i + 1 < n && a.value * points[i + 1].value < 0.0) {
      const Point& b = points[i + 1];
      add(a.phi_deg - a.value * (b.phi_deg - a.phi_deg) / (b.value - a.value), slope(a, b));
    }
  }
}

}  // namespace

TableValue interpolate(const std::vector<double>& nodes_deg,
                       const TableBranch& branch,
                       double phi_deg) {
  const std::size_t n = nodes_deg.size();
  if (phi_deg <= nodes_deg.front()) return {branch.cl.front(), branch.cl_delta.front()};
  if (phi_deg >= nodes_deg.back()) return {branch.cl.back(), branch.cl_delta.back()};
  // nodes_deg[i - 1] <= phi_deg < nodes_deg[i]; the clamp keeps a NaN phi in range (gives NaN).
  const auto above = std::upper_bound(nodes_deg.begin(), nodes_deg.end(), phi_deg);
  const std::size_t i = std::clamp<std::size_t>(above - nodes_deg.begin(), 1, n - 1);
  const double s = (phi_deg - nodes_deg[i - 1]) / (nodes_deg[i] - nodes_deg[i - 1]);
  return {std::lerp(branch.cl[i - 1], branch.cl[i], s),
          std::lerp(branch.cl_delta[i - 1], branch.cl_delta[i], s)};
}

void validate_table(const AeroTable& table) {
  const std::vector<double>& phi = table.phi_deg;
  if (phi.size() < 2)
    fail("phi_deg", "has " + std::to_string(phi.size()) + " values, needs at least 2");
  check_finite("phi_deg", phi);
  for (std::size_t i = 1; i < phi.size(); ++i) {
    if (phi[i] <= phi[i - 1]) {
      fail("phi_deg",
           "not strictly increasing at index " + std::to_string(i) + " (" + show(phi[i]) +
               " after " + show(phi[i - 1]) + ")");
    }
  }
  check_branch("up", table.up, phi.size());
  check_branch("down", table.down, phi.size());
  if (!std::isfinite(table.clp)) fail("clp", "not finite");
}

std::vector<HysteresisLoop> hysteresis_loops(const AeroTable& table, double tolerance) {
  validate_table(table);
  if (!(tolerance >= 0.0)) {
    throw std::invalid_argument("model.hysteresis_tolerance: must be >= 0, is " + show(tolerance));
  }
  const std::vector<double>& phi = table.phi_deg;
  const std::size_t n = phi.size();
  std::vector<HysteresisLoop> loops;
  for (std::size_t i = 0; i < n; ++i) {
    const double difference = std::abs(table.up.cl[i] - table.down.cl[i]);
    if (difference <= tolerance) continue;
    const bool continues_run =
        i > 0 && std::abs(table.up.cl[i - 1] - table.down.cl[i - 1]) > tolerance;
    if (!continues_run) loops.push_back({i > 0 ? phi[i - 1] : -kInf, kInf, 0.0});
    HysteresisLoop& loop = loops.back();
    loop.max_cl_difference = std::max(loop.max_cl_difference, difference);
    loop.phi_high_deg = i + 1 < n ? phi[i + 1] : kInf;
  }
  return loops;
}

Level2Model::Level2Model(AeroTable table,
                         bool hysteresis,
                         TableBranchKind memoryless_branch,
                         double tolerance,
                         double roll_constant)
    : table_(std::move(table)),
      hysteresis_(hysteresis),
      memoryless_branch_(memoryless_branch),
      k_(roll_constant) {
  validate_table(table_);
  if (hysteresis_) loops_ = hysteresis_loops(table_, tolerance);
}

std::vector<Sweep> Level2Model::initial_branches(double phi) const {
  // From phi = 0 at rest (a loop containing 0 keeps the default kUp), then to phi.
  return updated_branches(updated_branches(std::vector<Sweep>(loops_.size(), Sweep::kUp), 0.0),
                          phi);
}

std::vector<Sweep> Level2Model::updated_branches(const std::vector<Sweep>& branches,
                                                 double phi) const {
  if (branches.size() != loops_.size()) {
    throw std::invalid_argument("Level2Model: one relay per hysteresis loop expected");
  }
  // In radians, so that a phi converted from a loop end in degrees is at that end.
  std::vector<Sweep> updated = branches;
  for (std::size_t i = 0; i < loops_.size(); ++i) {
    if (phi >= loops_[i].phi_high_deg * kRadPerDeg) updated[i] = Sweep::kDown;
    if (phi <= loops_[i].phi_low_deg * kRadPerDeg) updated[i] = Sweep::kUp;
  }
  return updated;
}

const TableBranch& Level2Model::sweep_at(double phi_deg, const std::vector<Sweep>& branches) const {
  if (!hysteresis_) {
    switch (memoryless_branch_) {
      case TableBranchKind::kUp:
        return table_.up;
      case TableBranchKind::kDown:
        return table_.down;
      case TableBranchKind::kOutward:
        return phi_deg >= 0.0 ? table_.up : table_.down;
    }
  }
  if (branches.size() != loops_.size()) {
    throw std::invalid_argument("Level2Model: one relay per hysteresis loop expected");
  }
  for (std::size_t i = 0; i < loops_.size(); ++i) {
    if (strictly_inside(loops_[i], phi_deg)) {
      return branches[i] == Sweep::kUp ? table_.up : table_.down;
    }
  }
  return table_.up;
}

double Level2Model::cl(double phi,
                       double rate,
                       double delta,
                       const std::vector<Sweep>& branches) const {
  const double phi_deg = phi / kRadPerDeg;
  const TableValue v = interpolate(table_.phi_deg, sweep_at(phi_deg, branches), phi_deg);
  return v.cl + table_.clp * rate + v.cl_delta * delta;
}

RollState rk2_step(const Level2Model& model,
                   const RollState& q,
                   double tau,
                   double dtau,
                   const std::vector<Sweep>& branches,
                   const std::function<double(double)>& delta_rad) {
  const auto acceleration = [&](double t, const RollState& s) {
    return model.roll_constant() * model.cl(s.phi, s.rate, delta_rad(t), branches);
  };
  const double a0 = acceleration(tau, q);
  const RollState predictor{q.phi + dtau * q.rate, q.rate + dtau * a0};  // explicit Euler
  const double a1 = acceleration(tau + dtau, predictor);
  return {q.phi + 0.5 * dtau * (q.rate + predictor.rate), q.rate + 0.5 * dtau * (a0 + a1)};
}

std::string_view branch_name(EquilibriumBranch branch) {
  switch (branch) {
    case EquilibriumBranch::kUp:
      return "up";
    case EquilibriumBranch::kDown:
      return "down";
    case EquilibriumBranch::kOutward:
      return "outward";
  }
  return "unknown";
}

std::vector<StaticEquilibrium> static_equilibria(const AeroTable& table,
                                                 double delta_deg,
                                                 double tolerance) {
  const std::vector<HysteresisLoop> loops = hysteresis_loops(table, tolerance);
  std::vector<StaticEquilibrium> equilibria;
  for (EquilibriumBranch branch :
       {EquilibriumBranch::kUp, EquilibriumBranch::kDown, EquilibriumBranch::kOutward}) {
    append_zeros(
        branch_points(table, branch, delta_deg * kRadPerDeg, loops), branch, loops, equilibria);
  }
  return equilibria;
}

}  // namespace rollsim::dynamics
