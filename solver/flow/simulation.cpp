// SPDX-License-Identifier: MIT
#include "flow/simulation.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

#include "bc/boundaries.hpp"
#include "core/parallel.hpp"
#include "flow/diverged.hpp"
#include "flow/free_stream.hpp"

namespace rollsim::flow {
namespace {

double degrees(double rad) { return rad * 180.0 / std::numbers::pi; }

// Adds the seconds of its lifetime to `total`.
class ScopedTimer {
 public:
  explicit ScopedTimer(double& total) : total_(total) {}
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;
  ~ScopedTimer() {
    total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  double& total_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

bool free_to_roll(CouplingKind c) {
  return c != CouplingKind::kPrescribed && c != CouplingKind::kFixed;
}

dynamics::RollState initial_roll(const MotionSettings& motion) {
  return free_to_roll(motion.coupling) ? dynamics::initial_state(motion)
                                       : dynamics::prescribed_state(motion, 0.0);
}

// The finest level's cell states, one cell's conserved variables after the other.
void copy_interior(const FlowLevel& L, Eigen::VectorXd& v) {
  const int ni = L.block.ci();
  const int nj = L.block.cj();
  const int nk = L.block.ck();
  v.resize(5 * static_cast<Eigen::Index>(ni) * nj * nk);
#pragma omp parallel for
  for (int k = 0; k < nk; ++k) {
    for (int j = 0; j < nj; ++j) {
      for (int i = 0; i < ni; ++i) {
        const Eigen::Index c = (static_cast<Eigen::Index>(k) * nj + j) * ni + i;
        v.segment<5>(5 * c) = L.U(i, j, k).q;
      }
    }
  }
}

Cons rolled(const Cons& u, double phi) {
  return Cons(u.rho(), grid::roll_about_x(u.momentum(), phi), u.rho_E());
}

}  // namespace

Simulation Simulation::start(const CaseSpec& spec,
                             const std::optional<Array3<Cons>>& steady_start,
                             const std::function<void(const CycleRecord&)>& steady_progress) {
  validate(spec);
  grid::CoGrid body = grid::generate_c_o_grid(grid_spec_of(spec.grid));
  const double delta0 = dynamics::Schedule(spec.schedule).delta_deg(0.0);
  const dynamics::RollState roll0 = initial_roll(spec.motion);

  // The steady solution in body axes at the initial attitude, then turned into the wind frame.
  CaseSpec steady = spec;
  steady.steady.phi_deg = degrees(roll0.phi);
  steady.steady.delta_deg = delta0;
  Array3<Vec3> nodes;
  grid::ElevonDeformation(body, grid::ElevonSpec{}).deform(delta0, nodes);
  SteadySolver solver(steady, body.topology, std::move(nodes));
  if (steady_start) solver.set_state(*steady_start);
  const SteadyOutcome outcome = solver.solve(steady_progress);
  SimulationState state;
  state.pose = {roll0.phi, delta0};
  state.U = solver.state();
  for (Cons& u : state.U) u = rolled(u, roll0.phi);

  Simulation sim(spec, std::move(body), std::move(state));
  // Level 0 is measured on the rolled grid like every later level.
  const ForceCoefficients f = sim.forces(sim.state_.pose);
  sim.state_.roll = dynamics::start_history(roll0, f.Cl());
  StepRecord r = sim.record_of(f, sim.state_.pose);
  r.inner_cycles = outcome.cycles;
  r.inner_residual = outcome.history.empty() ? 0.0 : outcome.history.back().residual;
  r.inner_drop_orders = outcome.residual_drop_orders;
  sim.state_.history.push_back(r);
  return sim;
}

Simulation Simulation::resume(const CaseSpec& spec, SimulationState state) {
  validate(spec);
  if (state.history.size() != static_cast<std::size_t>(state.step) + 1) {
    throw std::invalid_argument("resume: the state holds " + std::to_string(state.history.size()) +
                                " history rows for step " + std::to_string(state.step));
  }
  grid::CoGrid body = grid::generate_c_o_grid(grid_spec_of(spec.grid));
  return Simulation(spec, std::move(body), std::move(state));
}

Simulation::Simulation(const CaseSpec& spec, grid::CoGrid body, SimulationState state)
    : spec_(spec),
      body_(std::move(body)),
      motion_(body_, grid::ElevonSpec{}),
      schedule_(spec.schedule),
      steps_total_(static_cast<int>(std::llround(spec.time.tau_end / spec.time.dtau))),
      state_(std::move(state)) {
  if (free_to_roll(spec_.motion.coupling))
    integrator_ = dynamics::make_roll_integrator(spec_.motion);
  motion_.place(state_.pose.phi, state_.pose.delta_deg, nodes_now_);
  const Gas gas{spec_.flow.gamma};
  FlowLevel fine =
      make_flow_level(grid::make_block(body_.topology, nodes_now_),
                      bc::c_o_boundaries(),
                      flux::make_scheme(spec_.numerics, 0),
                      gas,
                      free_stream_state(spec_.flow.mach, spec_.flow.alpha_deg, 0.0, gas));
  set_interior_state(fine, state_.U, "simulation state");
  multigrid_ = time::make_multigrid(std::move(fine), inner_numerics(spec_));
  if (spec_.time.inner_anderson_depth > 0) anderson_.emplace(spec_.time.inner_anderson_depth);
  // The levels at rest that move_grid rolls, and their volumes, which a roll keeps.
  at_rest_ = multigrid_->level_blocks(grid::make_block(body_.topology, body_nodes()));
  at_rest_delta_ = state_.pose.delta_deg;
  volume_now_ = at_rest_.front().metrics.volume;
  if (state_.step > 0) {
    Array3<Vec3> nodes_prev;
    motion_.deflect(state_.pose_prev.delta_deg, nodes_prev);
    volume_prev_ = grid::compute_metrics(nodes_prev).volume;
    motion_.place(state_.pose_prev.phi, state_.pose_prev.delta_deg, nodes_prev);
    swept_now_ = grid::swept_volumes(nodes_prev, nodes_now_);
  }
}

Array3<Vec3> Simulation::body_nodes() const {
  Array3<Vec3> nodes;
  motion_.deflect(state_.pose.delta_deg, nodes);
  return nodes;
}

Array3<Cons> Simulation::body_state() const {
  Array3<Cons> U = state_.U;
  for (Cons& u : U) u = rolled(u, -state_.pose.phi);
  return U;
}

const StepRecord& Simulation::physical_step() {
  const ScopedTimer timer(costs_.step_s);
  const int step = state_.step + 1;
  const double tau = tau_of(step);
  const double dtau = spec_.time.dtau;
  const time::BackwardDifference bdf = state_.step > 0 ? time::kBdf2 : time::kBdf1;
  FlowLevel& fine = multigrid_->finest();
  fine.physical_source =
      time::physical_source(bdf, dtau, volume_now_, state_.U, volume_prev_, state_.U_prev);
  multigrid_->set_physical_rate(bdf.c_new / dtau);

  dynamics::RollState roll = integrator_ ? integrator_->predict(state_.roll, dtau)
                                         : dynamics::prescribed_state(spec_.motion, tau);
  GridPose pose{roll.phi, schedule_.delta_deg(tau)};
  move_grid(pose, bdf);
  const std::optional<double> residual_of_previous = choose_start();
  const InnerOutcome inner = converge_step(step, bdf, roll, pose, residual_of_previous);
  const ForceCoefficients& f = inner.forces;
  if (integrator_ && !integrator_->strongly_coupled()) {
    roll = integrator_->update(state_.roll, f.Cl(), dtau);
  }
  state_.roll = dynamics::advance(state_.roll, roll, f.Cl());
  accept(pose);
  StepRecord r;
  {
    const ScopedTimer timer(costs_.forces_s);
    r = record_of(f, pose);
  }
  r.step = step;
  r.tau = tau;
  r.phi_deg = degrees(roll.phi);
  r.dphi_dtau = roll.rate;
  r.inner_cycles = inner.cycles;
  r.inner_residual = inner.residual;
  r.inner_drop_orders = inner.drop_orders;
  state_.history.push_back(r);
  ++costs_.steps;
  costs_.inner_cycles += inner.cycles;
  return state_.history.back();
}

Simulation::InnerOutcome Simulation::converge_step(int step,
                                                   const time::BackwardDifference& bdf,
                                                   dynamics::RollState& roll,
                                                   GridPose& pose,
                                                   std::optional<double> reference) {
  const TimeSettings& t = spec_.time;
  InnerOutcome out;
  double first = reference.value_or(0.0);
  double cl_before = std::numeric_limits<double>::quiet_NaN();
  const bool strong = integrator_ && integrator_->strongly_coupled();
  const double dtau = t.dtau;
  if (anderson_) anderson_->reset();
  while (true) {
    if (anderson_) copy_interior(multigrid_->finest(), inner_before_);
    out.residual = multigrid_->cycle();
    ++out.cycles;
    if (!std::isfinite(out.residual)) {
      throw Diverged("step " + std::to_string(step) +
                     ": the inner residual is not finite at cycle " + std::to_string(out.cycles) +
                     " (lower time.dtau or numerics.cfl?)");
    }
    if (out.cycles == 1 && !reference) first = out.residual;
    out.forces = forces(pose);
    const double cl = out.forces.Cl();
    if (strong) roll = integrator_->update(state_.roll, cl, dtau);
    out.drop_orders = first > 0.0 && out.residual > 0.0 ? std::log10(first / out.residual) : 0.0;
    const bool settled = std::abs(cl - cl_before) < t.inner_cl_change;
    if (out.residual == 0.0 || out.drop_orders >= t.inner_residual_drop || settled ||
        out.cycles >= t.inner_max_cycles) {
      return out;
    }
    cl_before = cl;
    if (anderson_) accelerate();
    if (strong) {
      pose.phi = roll.phi;
      move_grid(pose, bdf);
    }
  }
}

std::optional<double> Simulation::choose_start() {
  if (spec_.time.inner_start != InnerStartKind::kExtrapolated || state_.step == 0) {
    return std::nullopt;
  }
  FlowLevel& fine = multigrid_->finest();
  const double from_previous = multigrid_->fine_residual();
  Array3<Cons> guess = state_.U;
  const std::size_t n = guess.size();
#pragma omp parallel for if (worth_threads(n))
  for (std::size_t c = 0; c < n; ++c) {
    const Cons extrapolated(Vec5(2.0 * state_.U.data()[c].q - state_.U_prev.data()[c].q));
    if (admissible(extrapolated, fine.gas)) guess.data()[c] = extrapolated;
  }
  set_interior_state(fine, guess, "extrapolated start");
  if (multigrid_->fine_residual() < from_previous) {
    ++costs_.extrapolated_starts;
  } else {
    set_interior_state(fine, state_.U, "simulation state");
  }
  return from_previous;
}

void Simulation::accelerate() {
  FlowLevel& L = multigrid_->finest();
  copy_interior(L, inner_image_);
  anderson_->mix(inner_before_, inner_image_);
  const int ni = L.block.ci();
  const int nj = L.block.cj();
  const int nk = L.block.ck();
#pragma omp parallel for
  for (int k = 0; k < nk; ++k) {
    for (int j = 0; j < nj; ++j) {
      for (int i = 0; i < ni; ++i) {
        const Eigen::Index c = (static_cast<Eigen::Index>(k) * nj + j) * ni + i;
        const Cons mixed(Vec5(inner_image_.segment<5>(5 * c)));
        if (admissible(mixed, L.gas)) L.U(i, j, k) = mixed;
      }
    }
  }
  bc::update_primitives_and_ghosts(L.block, L.bc, L.free_stream, L.gas, L.U, L.W);
}

void Simulation::move_grid(const GridPose& pose, const time::BackwardDifference& bdf) {
  const ScopedTimer timer(costs_.grid_motion_s);
  // The elevons move once per step, the roll in every inner cycle of the strong couplings: the
  // deflected levels at rest and their metrics are kept until the deflection changes.
  if (at_rest_delta_ != pose.delta_deg) {
    Array3<Vec3> nodes;
    motion_.deflect(pose.delta_deg, nodes);
    at_rest_ = multigrid_->level_blocks(grid::make_block(body_.topology, std::move(nodes)));
    at_rest_delta_ = pose.delta_deg;
  }
  multigrid_->roll_levels(at_rest_, pose.phi);
  swept_new_ = grid::swept_volumes(nodes_now_, multigrid_->finest().block.nodes);
  multigrid_->set_face_speeds(time::gcl_face_speeds(bdf, spec_.time.dtau, swept_new_, swept_now_));
}

ForceCoefficients Simulation::forces(const GridPose& pose) {
  const ScopedTimer timer(costs_.forces_s);
  FlowLevel& L = multigrid_->finest();
  // The state after the last coarse-grid correction, not the one of the last RK stage.
  bc::update_primitives_and_ghosts(L.block, L.bc, L.free_stream, L.gas, L.U, L.W);
  const double phi = degrees(pose.phi);
  return integrate_forces(L.block,
                          L.bc,
                          L.W,
                          L.gas,
                          L.free_stream.p(),
                          spec_.flow.alpha_deg,
                          phi,
                          force_references(spec_.motion),
                          phi);
}

StepRecord Simulation::record_of(const ForceCoefficients& f, const GridPose& pose) const {
  const FlowLevel& L = multigrid_->finest();
  const VortexBreakdown b = detect_breakdown(L.block, L.W, L.free_stream, L.gas);
  StepRecord r;
  r.step = state_.step;
  r.tau = tau();
  r.phi_deg = degrees(pose.phi);
  r.dphi_dtau = state_.roll.state.rate;
  r.Cl = f.Cl();
  r.delta_deg = pose.delta_deg;
  r.CL = f.CL;
  r.CD = f.CD;
  r.Cn = f.Cn();
  r.breakdown_port_x = b.port.criteria.reversed_flow_x;
  r.breakdown_starboard_x = b.starboard.criteria.reversed_flow_x;
  return r;
}

void Simulation::accept(const GridPose& pose) {
  const FlowLevel& L = multigrid_->finest();
  state_.U_prev = std::move(state_.U);
  state_.U = interior_state(L);
  volume_prev_ = std::move(volume_now_);
  volume_now_ = L.block.metrics.volume;
  swept_now_ = std::move(swept_new_);
  nodes_now_ = L.block.nodes;
  state_.pose_prev = state_.pose;
  state_.pose = pose;
  ++state_.step;
}

}  // namespace rollsim::flow
