// SPDX-License-Identifier: MIT
// The coupled free-to-roll simulation ("level 3"): the Euler equations in dual time on the grid
// that rolls with the wing and deforms with the elevons, coupled to the roll equation
// phi'' = K C_l (testcase.md 3 and 4). The flow is solved in the wind frame; reported angles,
// rates and coefficients are the body's. No I/O: the caller writes histories and checkpoints
// from state().
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "case/case.hpp"
#include "dynamics/roll.hpp"
#include "dynamics/schedule.hpp"
#include "flow/simulation_state.hpp"
#include "flow/steady.hpp"
#include "grid/c_o_grid.hpp"
#include "grid/grid_motion.hpp"
#include "time/anderson.hpp"
#include "time/dual_time.hpp"
#include "time/multigrid.hpp"

namespace rollsim::flow {

// Where the wall time of the physical steps went (the state never depends on it).
struct StepCosts {
  int steps = 0;
  long inner_cycles = 0;
  double step_s = 0.0;          // whole physical steps
  double grid_motion_s = 0.0;   // placing the grid, metrics, swept volumes, coarse geometry
  double forces_s = 0.0;        // force integration (every inner cycle) and breakdown detection
  int extrapolated_starts = 0;  // steps whose inner cycles started from the extrapolation
};

class Simulation {
 public:
  // A run from the steady solution at its initial attitude (motion.phi0_deg, the schedule's
  // delta at tau = 0), converged with the case's steady settings from steady_start (body axes,
  // e.g. the solution of steady.restart) or the free stream; steady_progress sees its cycles.
  static Simulation start(const CaseSpec& spec,
                          const std::optional<Array3<Cons>>& steady_start = std::nullopt,
                          const std::function<void(const CycleRecord&)>& steady_progress = {});
  // A run continued from a state (a checkpoint of the same case).
  static Simulation resume(const CaseSpec& spec, SimulationState state);

  // Physical step n + 1: the schedule's delta, the roll prediction and the grid moved there,
  // pseudo-time cycles on the BDF residual (the strong couplings update the roll and move the
  // grid in each), the roll correction, the history row. Returns that row.
  const StepRecord& physical_step();

  int steps_total() const { return steps_total_; }
  bool finished() const { return state_.step >= steps_total_; }
  double tau() const { return tau_of(state_.step); }
  const SimulationState& state() const { return state_; }
  const StepCosts& costs() const { return costs_; }
  const CaseSpec& spec() const { return spec_; }
  const FlowLevel& finest() const { return multigrid_->finest(); }
  const grid::CoGridTopology& topology() const { return body_.topology; }
  // The nodes of the current deflection in body axes (not rolled), for surface pictures.
  Array3<Vec3> body_nodes() const;
  // The flow at level n in body axes, the frame of a steady solution (steady.restart's).
  Array3<Cons> body_state() const;

 private:
  Simulation(const CaseSpec& spec, grid::CoGrid body, SimulationState state);

  struct InnerOutcome {
    ForceCoefficients forces;  // of the last cycle
    int cycles = 0;
    double residual = 0.0;     // of the last cycle
    double drop_orders = 0.0;  // log10(residual of U^n on the step's equations / last residual)
  };

  double tau_of(int step) const { return step * spec_.time.dtau; }
  // The pseudo-time cycles of step `step` on the grid at `pose`, until the inner residual has
  // dropped enough, C_l has settled, or the cycles run out; the strong couplings update `roll`
  // and move the grid (`pose`) after every cycle.
  // The drop is measured from `reference` when given, else from the first cycle's residual (that
  // of U^n either way).
  InnerOutcome converge_step(int step,
                             const time::BackwardDifference& bdf,
                             dynamics::RollState& roll,
                             GridPose& pose,
                             std::optional<double> reference);
  // With time.inner_start extrapolated (and a level n - 1), the finest level starts the step
  // from 2 U^n - U^(n-1), cell by cell where that is physical, if that lowers the residual of
  // the step's equations below U^n's; returns U^n's residual, which the inner drop is then
  // measured from, so that the step ends at the residual it would end at without it.
  std::optional<double> choose_start();
  // With time.inner_anderson_depth, the finest level after a cycle from inner_before_ moves on
  // to the Anderson combination of the step's cycles, cell by cell where that is physical.
  void accelerate();
  // Puts the finest level's grid at `pose` for the step from level n: nodes, metrics and the
  // face speeds of the GCL from the swept volumes; the coarse levels follow.
  void move_grid(const GridPose& pose, const time::BackwardDifference& bdf);
  ForceCoefficients forces(const GridPose& pose);
  StepRecord record_of(const ForceCoefficients& f, const GridPose& pose) const;
  void accept(const GridPose& pose);

  CaseSpec spec_;
  grid::CoGrid body_;
  grid::GridMotion motion_;
  dynamics::Schedule schedule_;
  std::optional<dynamics::RollIntegrator> integrator_;  // none for prescribed and fixed motion
  std::unique_ptr<time::Multigrid> multigrid_;
  std::optional<time::AndersonMixing> anderson_;  // of the inner cycles (none: depth 0)
  Eigen::VectorXd inner_before_;                  // the finest level's state before a cycle
  Eigen::VectorXd inner_image_;                   // ... and after it
  int steps_total_ = 0;
  StepCosts costs_;

  SimulationState state_;
  Array3<Vec3> nodes_now_;            // the grid at level n
  Array3<double> volume_now_;         // cell volumes at level n
  Array3<double> volume_prev_;        // ... and n - 1
  grid::FaceScalars swept_now_;       // volumes swept from level n - 1 to n
  grid::FaceScalars swept_new_;       // ... and from n to the grid of the current iterate
  std::vector<grid::Block> at_rest_;  // every level deflected by at_rest_delta_, not rolled
  std::optional<double> at_rest_delta_;
};

}  // namespace rollsim::flow
