// SPDX-License-Identifier: MIT
// The aerodynamic database of the level-2 model (testcase.md 8): steady level-3 solutions over
// the roll angles and elevon deflections of the case's `database` settings, and the roll damping
// C_lp identified from a forced roll oscillation of the level-3 solver.
//
// Static hysteresis of vortex breakdown (testcase.md 7) makes C_l depend on where the flow came
// from, so the roll angles are swept for each deflection: upwards from phi_min, each point
// restarted from the solution of the one before, then downwards from phi_max. The up sweep
// starts from the free stream; the down sweep starts from the up sweep's last solution, and as
// that is the converged solution at phi_max already, the down sweep's first point is that
// point itself (converging it again would spend cycles on a residual that cannot drop further).
//
// The roll damping: phi = A sin(k tau) about phi = 0 at delta = 0 (motion coupling prescribed,
// time.dtau), and the least-squares fit C_l = c_0 + c_phi phi + C_lp p, p = dphi/dtau, over all
// periods but the first (the start-up transient). As a check, a free run released from rest at
// phi = A decays as phi'' = K (c_phi phi + C_lp p): a damped oscillation with sigma = -K C_lp / 2
// and omega^2 = -K c_phi - sigma^2; its damped fit (dynamics/equilibrium.hpp) gives sigma.
//
// The builder works one item (a steady point, or the damping) at a time, so that its driver can
// checkpoint between items; its state is all a resumed builder needs to continue bit for bit.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "case/case.hpp"
#include "core/array3.hpp"
#include "core/state.hpp"
#include "dynamics/aero_table.hpp"
#include "dynamics/equilibrium.hpp"
#include "flow/breakdown.hpp"
#include "flow/forces.hpp"

namespace rollsim::flow {

struct DatabasePoint {
  bool up = true;  // of the sweep upwards in phi (else downwards)
  double delta_deg = 0.0;
  double phi_deg = 0.0;
  ForceCoefficients forces;  // of the converged steady solution
  int cycles = 0;
  double residual_drop_orders = 0.0;
  bool converged = false;
  // By each criterion; the primary one, reversed_flow_x, is the point's breakdown position.
  BreakdownCriteria breakdown_port;
  BreakdownCriteria breakdown_starboard;
};

// A point's breakdown positions by the names that database.h5, the service's database_points
// table and its JSON give them: breakdown_<side>_x for the primary criterion (the name from when
// points kept only that one), breakdown_<side>_<criterion> for the others.
struct PointBreakdownField {
  const char* name;
  bool starboard;  // else port
  std::optional<double> BreakdownCriteria::*x;
};
inline constexpr PointBreakdownField kPointBreakdownFields[] = {
    {"breakdown_port_x", false, &BreakdownCriteria::reversed_flow_x},
    {"breakdown_starboard_x", true, &BreakdownCriteria::reversed_flow_x},
    {"breakdown_port_deceleration_x", false, &BreakdownCriteria::deceleration_x},
    {"breakdown_port_total_pressure_x", false, &BreakdownCriteria::total_pressure_x},
    {"breakdown_port_helicity_x", false, &BreakdownCriteria::helicity_x},
    {"breakdown_starboard_deceleration_x", true, &BreakdownCriteria::deceleration_x},
    {"breakdown_starboard_total_pressure_x", true, &BreakdownCriteria::total_pressure_x},
    {"breakdown_starboard_helicity_x", true, &BreakdownCriteria::helicity_x}};

// Files and uploads from before points kept the four criteria have the primary fields only.
constexpr bool is_primary(const PointBreakdownField& f) {
  return f.x == &BreakdownCriteria::reversed_flow_x;
}

// The field `f` of a point, or of any record with the same two members (the service's row).
template <class Point>
auto& breakdown_field(Point& p, const PointBreakdownField& f) {
  auto& side = f.starboard ? p.breakdown_starboard : p.breakdown_port;
  return side.*f.x;
}

struct RollDamping {
  // C_l = cl0 + cl_phi phi + clp p over the forced oscillation (phi [rad], p [rad per unit tau])
  double clp = 0.0;
  double cl0 = 0.0;
  double cl_phi = 0.0;
  double r_squared = 0.0;  // of that fit
  int samples = 0;         // time steps in the fit
  // sqrt(-K cl_phi - (K clp / 2)^2): the free decay's frequency this fit predicts; none if it
  // predicts no oscillation [rad per unit tau]
  std::optional<double> predicted_frequency;
  std::optional<double> clp_free_decay;               // -2 sigma / K of the free decay's fit
  std::optional<dynamics::DampedFit> free_decay_fit;  // sigma, omega, R^2, ... of that fit

  bool operator==(const RollDamping&) const = default;
};

struct AeroDatabase {
  double alpha_deg = 17.0;
  double mach = 0.5;
  std::vector<double> phi_deg;    // the swept roll angles, increasing
  std::vector<double> delta_deg;  // the deflections, in the case's order
  // In the order computed: per deflection the up sweep, then the down sweep
  std::vector<DatabasePoint> points;
  std::optional<RollDamping> damping;
};

// The model table: per sweep, cl = C_l at delta = 0 and cl_delta the least-squares slope through
// it over the other deflections, sum d (C_l(d) - C_l(0)) / sum d^2 with d in radians (0 if 0 is
// the only deflection); clp from the damping. Throws std::invalid_argument if a point or the
// damping is missing.
dynamics::AeroTable table_of(const AeroDatabase& database);

// The roll angles of the settings, phi_min to phi_max in equal steps.
std::vector<double> database_phi_deg(const DatabaseSettings& settings);

// Receives progress text, one line at a time without its line end.
using ProgressLines = std::function<void(const std::string& line)>;

class DatabaseBuilder {
 public:
  struct State {
    std::vector<DatabasePoint> points;  // done so far, in the order of the items
    // The last solution of the current sweep (interior cells, body axes); empty at the start of
    // a deflection's up sweep
    Array3<Cons> restart;
    std::optional<RollDamping> damping;  // the last item
  };

  // Throws std::invalid_argument naming the case path of a setting that is out of range.
  explicit DatabaseBuilder(const CaseSpec& spec);
  // Continues from a state of the same case; throws std::invalid_argument if the state is not
  // one this case's items lead to.
  static DatabaseBuilder resume(const CaseSpec& spec, State state);

  // One steady point per deflection, sweep and roll angle, then the damping.
  int items_total() const { return static_cast<int>(plan_.size()) + 1; }
  int items_done() const;
  bool finished() const { return state_.damping.has_value(); }

  // The next item: a steady point (restarted from state().restart, or the free stream when it is
  // empty), or, last, the forced oscillation and the free decay. progress sees a line per ten
  // output.progress_every steady cycles and per output.progress_every time steps. Throws
  // std::logic_error when finished; flow::Diverged from the solver.
  void next(const ProgressLines& progress = {});

  const State& state() const { return state_; }
  const CaseSpec& spec() const { return spec_; }
  // What is done so far.
  AeroDatabase result() const;

 private:
  struct PointKey {
    bool up;
    double delta_deg;
    double phi_deg;
  };

  DatabaseBuilder(const CaseSpec& spec, State state);
  void solve_point(const PointKey& key, const ProgressLines& progress);
  RollDamping identify_damping(const ProgressLines& progress) const;

  CaseSpec spec_;
  std::vector<double> phi_deg_;
  std::vector<PointKey> plan_;  // the steady items in order
  State state_;
};

}  // namespace rollsim::flow
