// SPDX-License-Identifier: MIT
// The 5-stage hybrid Runge-Kutta pseudo-time step (Jameson, Schmidt and Turkel; Martinelli):
//
//   U^(s) = U^(0) - alpha_s dt / V [Q(U^(s-1)) - D^(s-1) + P],
//   D^(s-1) = beta_s D(U^(s-1)) + (1 - beta_s) D^(s-2),
//
// with the dissipation evaluated at stages 1, 3 and 5 only and blended, local time steps and
// implicit residual smoothing of each stage's residual. In dual time the residual is the
// unsteady R* (flow_level.hpp) and its physical-time term is treated point-implicitly
// (Melson, Sanetrik and Atkins 1993): each stage's step is dt / (1 + alpha_s c_new dt / dtau),
// which keeps the stages stable where the local pseudo time step exceeds the physical one.
#pragma once

#include <array>
#include <vector>

#include "flow/flow_level.hpp"
#include "time/residual_smoothing.hpp"

namespace rollsim::time {

struct Rk5Coeffs {
  std::array<double, 5> alpha{0.25, 1.0 / 6.0, 0.375, 0.5, 1.0};
  std::array<double, 5> beta{1.0, 0.0, 0.56, 0.0, 0.44};
};

// For upwind schemes: the dissipation at every stage, with van Leer, Tai and Thomas's
// multigrid-optimal 5-stage coefficients (their dissipation is not a separate small term).
inline Rk5Coeffs upwind_rk5() {
  return {{0.0695, 0.1602, 0.2898, 0.5060, 1.0}, {1.0, 1.0, 1.0, 1.0, 1.0}};
}

struct PseudoTime {
  double cfl = 6.0;
  Rk5Coeffs rk;
};

// One RK5 step of the level; returns the RMS density residual (R_rho / V) of its first stage.
double rk5_step(flow::FlowLevel& level, const ResidualSmoother& smoother, const PseudoTime& pt);

// R = Q - D + P (+ the physical-time term) of the level at its current U (ghosts and time step
// refreshed), into level.Q.
void full_residual(flow::FlowLevel& level, double cfl);

// sqrt(sum over cells of (R_rho / V)^2 / cells) of the level from the sums of each k plane,
// added in plane order (the same for any number of threads).
double rms_of_planes(const flow::FlowLevel& level, const std::vector<double>& plane_sums);

// full_residual, and the RMS of its density residual per volume (the figure the steps return).
double residual_rms(flow::FlowLevel& level, double cfl);

}  // namespace rollsim::time
