// SPDX-License-Identifier: MIT
// The roll equation's integrators (testcase.md 3) and the prescribed motions.
#include "dynamics/roll.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rollsim::dynamics {
namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

bool is_free(CouplingKind coupling) {
  return coupling == CouplingKind::kTransferMatrix || coupling == CouplingKind::kTrapezoidal ||
         coupling == CouplingKind::kBdf2;
}

}  // namespace

RollHistory start_history(const RollState& initial, double cl) {
  return {initial, cl, RollState{}, 0.0, false};
}

RollHistory advance(const RollHistory& h, const RollState& next, double cl_next) {
  return {next, cl_next, h.state, h.cl, true};
}

double roll_constant(const MotionSettings& motion) {
  const double l = motion.l_ref;
  return motion.rho_inf * motion.s_ref * l * l * l / (2.0 * motion.inertia);
}

RollState prescribed_state(const MotionSettings& motion, double tau) {
  const double phi0 = motion.phi0_deg * kRadPerDeg;
  if (motion.coupling == CouplingKind::kFixed) return {phi0, 0.0};
  if (motion.coupling != CouplingKind::kPrescribed) {
    throw std::invalid_argument("motion.coupling: a free roll has no prescribed state");
  }
  const double a = motion.amplitude_deg * kRadPerDeg;
  const double k = motion.reduced_frequency;
  return {phi0 + a * std::sin(k * tau), a * k * std::cos(k * tau)};
}

RollState initial_state(const MotionSettings& motion) {
  return {motion.phi0_deg * kRadPerDeg, motion.dphi0_dtau};
}

RollIntegrator::RollIntegrator(CouplingKind coupling, double roll_constant)
    : coupling_(coupling), k_(roll_constant) {
  if (!is_free(coupling)) {
    throw std::invalid_argument(
        "motion.coupling: prescribed and fixed motions are not integrated (prescribed_state)");
  }
}

RollState RollIntegrator::predict(const RollHistory& h, double dtau) const {
  const double cl_guess = h.has_prev ? 2.0 * h.cl - h.cl_prev : h.cl;
  return update(h, cl_guess, dtau);
}

RollState RollIntegrator::update(const RollHistory& h, double cl_new, double dtau) const {
  const RollState& q = h.state;
  switch (coupling_) {
    case CouplingKind::kTransferMatrix:
      return {q.phi + dtau * q.rate + k_ * dtau * dtau * (2.0 * h.cl + cl_new) / 6.0,
              q.rate + k_ * dtau * (h.cl + cl_new) / 2.0};
    case CouplingKind::kTrapezoidal: {
      const double rate = q.rate + 0.5 * dtau * k_ * (h.cl + cl_new);
      return {q.phi + 0.5 * dtau * (q.rate + rate), rate};
    }
    case CouplingKind::kBdf2: {
      if (!h.has_prev) {
        const double rate = q.rate + dtau * k_ * cl_new;
        return {q.phi + dtau * rate, rate};
      }
      const RollState& p = h.state_prev;
      const double rate = (4.0 * q.rate - p.rate + 2.0 * dtau * k_ * cl_new) / 3.0;
      return {(4.0 * q.phi - p.phi + 2.0 * dtau * rate) / 3.0, rate};
    }
    case CouplingKind::kPrescribed:
    case CouplingKind::kFixed:
      break;
  }
  throw std::logic_error("RollIntegrator: not a free coupling");  // the constructor rejects these
}

RollIntegrator make_roll_integrator(const MotionSettings& motion) {
  return RollIntegrator(motion.coupling, roll_constant(motion));
}

}  // namespace rollsim::dynamics
