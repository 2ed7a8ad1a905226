// SPDX-License-Identifier: MIT
// The free-to-roll equation of motion phi'' = K C_l (testcase.md 3; phi in radians, tau the
// convective time) and its three couplings to the flow solver behind one interface:
//
//   transfer-matrix  exact integration of phi'' = K C_l(tau) with C_l linear over the step;
//                    loose: the caller moves the grid with predict() (C_l^{n+1} extrapolated as
//                    2 C_l^n - C_l^{n-1}, or C_l^n on the first step) and calls update() once
//                    after the step with the converged C_l^{n+1}.
//   trapezoidal      q^{n+1} = q^n + dtau/2 (R^{n+1} + R^n), q = (phi, phi'), R = (phi', K C_l).
//   bdf2             (3 q^{n+1} - 4 q^n + q^{n-1}) / (2 dtau) = R^{n+1}, BDF1 on the first step.
//                    The strong couplings call update() in every pseudo-time iteration with the
//                    latest C_l; predict() only gives the first iterate.
//
// All three assume a constant dtau between levels n-1, n and n+1 (the flow's BDF2 does too).
// Prescribed and fixed motions have no equation to integrate: prescribed_state() gives them.
#pragma once

#include "case/case.hpp"

namespace rollsim::dynamics {

struct RollState {
  double phi = 0.0;   // roll angle [rad]
  double rate = 0.0;  // d phi / d tau [rad per unit tau]

  bool operator==(const RollState&) const = default;
};

// What the integrators read: levels n and n-1. It is all a checkpoint must store for a restart
// that continues bit for bit.
struct RollHistory {
  RollState state;       // level n
  double cl = 0.0;       // C_l at level n
  RollState state_prev;  // level n-1, meaningful only if has_prev
  double cl_prev = 0.0;  // C_l at level n-1, meaningful only if has_prev
  bool has_prev = false;

  bool operator==(const RollHistory&) const = default;
};

// The history of a run that starts at `initial` with roll moment `cl` (no level n-1 yet).
RollHistory start_history(const RollState& initial, double cl);
// The history after accepting level n+1: n becomes n-1.
RollHistory advance(const RollHistory& h, const RollState& next, double cl_next);

// K = rho_inf S_ref l_ref^3 / (2 I_phi) [1 / unit tau^2]; 0.74531 for the defaults.
double roll_constant(const MotionSettings& motion);

// kFixed: phi0 at rest; kPrescribed: phi = phi0 + A sin(k tau) and its exact rate. Throws
// std::invalid_argument for the free couplings.
RollState prescribed_state(const MotionSettings& motion, double tau);

// phi0 and dphi0_dtau of the case, converted to radians.
RollState initial_state(const MotionSettings& motion);

class RollIntegrator {
 public:
  // Throws std::invalid_argument for kPrescribed and kFixed.
  RollIntegrator(CouplingKind coupling, double roll_constant);

  CouplingKind coupling() const { return coupling_; }
  // True for trapezoidal and bdf2: update() belongs inside the pseudo-time loop.
  bool strongly_coupled() const { return coupling_ != CouplingKind::kTransferMatrix; }

  // The state at level n+1 before anything is known about C_l^{n+1}: update() with the
  // extrapolated C_l^{n+1} = 2 C_l^n - C_l^{n-1} (C_l^n on the first step).
  RollState predict(const RollHistory& h, double dtau) const;
  // The state at level n+1 for a given C_l^{n+1}.
  RollState update(const RollHistory& h, double cl_new, double dtau) const;

 private:
  CouplingKind coupling_;
  double k_;
};

// The integrator of motion.coupling with the case's K. Throws for kPrescribed and kFixed.
RollIntegrator make_roll_integrator(const MotionSettings& motion);

}  // namespace rollsim::dynamics
