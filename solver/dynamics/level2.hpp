// SPDX-License-Identifier: MIT
// The level-2 roll model (testcase.md 8): phi'' = K C_l with
//
//   C_l = C_l(phi) + C_lp p + C_ldelta(phi) delta,   p = dphi/dtau,
//
// phi and delta in radians, C_l(phi) and C_ldelta(phi) interpolated linearly in a sweep of the
// coefficient table (dynamics/aero_table.hpp) and held at the end values outside its phi range
// (constant extrapolation: the table says nothing beyond, and a held value neither grows nor
// changes sign there).
//
// Memory of vortex breakdown. Positive phi lowers the port wing: at alpha 17 deg the port vortex
// bursts in a loop at phi > 0 and the starboard one in a loop at phi < 0, where the up and the
// down sweep differ (static hysteresis). The +10 deg equilibrium (port burst) is on the down
// sweep only, the -10 deg one on the up sweep only. The memoryless model reads one sweep (or the
// "outward" composite: up for phi >= 0, down below) and cannot reach them; the hysteresis model
// keeps one relay per loop that remembers which sweep the motion is on.
#pragma once

#include <functional>
#include <string_view>
#include <vector>

#include "case/case.hpp"
#include "dynamics/aero_table.hpp"
#include "dynamics/roll.hpp"

namespace rollsim::dynamics {

struct TableValue {
  double cl = 0.0;        // C_l at delta = 0
  double cl_delta = 0.0;  // dC_l / d delta [per rad]
};

// Linear interpolation of one branch, given at the nodes nodes_deg (a table's phi_deg), at
// phi_deg; the end values outside the nodes.
TableValue interpolate(const std::vector<double>& nodes_deg,
                       const TableBranch& branch,
                       double phi_deg);

// Checks a table: at least 2 nodes, strictly increasing phi, every branch vector the size of
// phi_deg, finite values. Throws std::invalid_argument starting with the field path
// "model.table.<field>: ..." (e.g. "model.table.up.cl: has 3 values, phi_deg has 5").
void validate_table(const AeroTable& table);

// A range of phi where the up and down sweeps differ: a maximal run of consecutive nodes with
// |up.cl - down.cl| > tolerance, from the last agreeing node below the run to the first agreeing
// node above it; -inf / +inf where the run reaches the end of the table. Between the ends the
// sweeps may differ; at and beyond them they agree, so a relay switching there makes no jump.
struct HysteresisLoop {
  double phi_low_deg = 0.0;
  double phi_high_deg = 0.0;
  double max_cl_difference = 0.0;  // max |up.cl - down.cl| over the run's nodes
};
// Validates the table and the tolerance (>= 0, "model.hysteresis_tolerance: ...").
std::vector<HysteresisLoop> hysteresis_loops(const AeroTable& table, double tolerance);

// The sweep a hysteresis relay is on. (Not "Branch": dynamics/equilibrium.hpp has that name.)
enum class Sweep { kUp, kDown };

// The level-2 model, memoryless (engine level2) or with hysteresis (engine level2-hysteresis).
// Hysteresis: one relay per loop (a Preisach-type play operator): phi >= the loop's high end ->
// kDown (the sweep that comes from above), phi <= its low end -> kUp; inside, it keeps its
// state. At phi the model reads the sweep of the loop phi lies in; outside every loop both
// sweeps agree and it reads up.
class Level2Model {
 public:
  // Validates the table (validate_table), and with hysteresis the tolerance (>= 0).
  // memoryless_branch is read only without hysteresis.
  Level2Model(AeroTable table,
              bool hysteresis,
              TableBranchKind memoryless_branch,
              double tolerance,
              double roll_constant);

  // The relays at the start of a run at phi [rad]: those reached from phi = 0 at rest, then
  // moving to phi. At phi = 0 a loop wholly above 0 is kUp, wholly below 0 kDown, and one
  // containing 0 kUp by convention. Empty for the memoryless model.
  std::vector<Sweep> initial_branches(double phi) const;
  // The relays after the motion reached phi [rad]; apply after each accepted step.
  std::vector<Sweep> updated_branches(const std::vector<Sweep>& branches, double phi) const;
  // C_l at phi [rad], rate [rad per unit tau] and delta [rad] with these relays (ignored by the
  // memoryless model; otherwise one per loop, std::invalid_argument if not).
  double cl(double phi, double rate, double delta, const std::vector<Sweep>& branches) const;

  const std::vector<HysteresisLoop>& loops() const { return loops_; }  // empty if memoryless
  double roll_constant() const { return k_; }

 private:
  const TableBranch& sweep_at(double phi_deg, const std::vector<Sweep>& branches) const;

  AeroTable table_;
  bool hysteresis_;
  TableBranchKind memoryless_branch_;
  std::vector<HysteresisLoop> loops_;
  double k_;
};

// One step of Heun's second-order Runge-Kutta scheme for q = (phi, rate),
// q' = (rate, K C_l(phi, rate, delta(tau))), from tau to tau + dtau with the relays held over the
// step; delta_rad(tau) is the schedule in radians.
RollState rk2_step(const Level2Model& model,
                   const RollState& q,
                   double tau,
                   double dtau,
                   const std::vector<Sweep>& branches,
                   const std::function<double(double)>& delta_rad);

enum class EquilibriumBranch { kUp, kDown, kOutward };
std::string_view branch_name(EquilibriumBranch branch);  // "up", "down", "outward"

struct StaticEquilibrium {
  double phi_deg = 0.0;
  double slope_per_rad = 0.0;  // dC_l / dphi at the zero [per rad]; +-inf at a jump
  bool stable = false;         // slope < 0: a restoring moment (K > 0)
  EquilibriumBranch branch = EquilibriumBranch::kUp;
  bool branch_only = false;  // strictly inside a hysteresis loop: the other sweep lacks it

  bool operator==(const StaticEquilibrium&) const = default;
};

// The static equilibria at a fixed delta [deg]: the zeros in phi, within the table's range, of
// C_l(phi) + C_ldelta(phi) delta on the up, the down and the outward branch, exact on the
// piecewise-linear interpolant, sorted by branch then phi.
//  - A sign change between two points is one zero, with the slope of that segment.
//  - Points where the value is exactly 0 (a node, or consecutive nodes: a neutral stretch) are
//    one zero at the stretch's midpoint, with the slope of the secant between its neighbouring
//    points (its own end at an end of the table): a stretch that the function crosses is stable
//    or unstable, one that it only touches has slope 0 and is not stable.
//  - The outward branch jumps at phi = 0 when 0 lies inside a hysteresis loop; a sign change across
//    the jump is a zero at 0 with slope -inf (stable) or +inf.
// Loops (for branch_only) are those of hysteresis_loops(table, tolerance).
std::vector<StaticEquilibrium> static_equilibria(const AeroTable& table,
                                                 double delta_deg,
                                                 double tolerance);

}  // namespace rollsim::dynamics
