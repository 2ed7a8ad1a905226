// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "dynamics/roll.hpp"
#include "dynamics/schedule.hpp"

namespace rollsim::dynamics {
namespace {

Schedule paper(double bump_amplitude) {
  ScheduleSettings settings;
  settings.bump_amplitude = bump_amplitude;
  return Schedule(settings);
}

TEST(Schedule, PaperPresetHasTheTableValuesAtItsBreakpoints) {
  const Schedule s = paper(3.0);
  EXPECT_EQ(s.segments().size(), 7u);
  EXPECT_DOUBLE_EQ(s.delta_deg(0.0), 0.0);
  EXPECT_DOUBLE_EQ(s.delta_deg(26.9), 0.0);
  EXPECT_DOUBLE_EQ(s.delta_deg(52.4), 5.0);
  EXPECT_DOUBLE_EQ(s.delta_deg(100.0), 5.0);
  EXPECT_DOUBLE_EQ(s.delta_deg(157.0), 5.0);
  EXPECT_NEAR(s.delta_deg(183.0), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(s.delta_deg(288.0), 0.0);
  EXPECT_DOUBLE_EQ(s.delta_deg(314.0), -3.0);
  EXPECT_NEAR(s.delta_deg(340.0), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(s.delta_deg(400.0), 0.0);
  EXPECT_NEAR(s.delta_deg((26.9 + 52.4) / 2.0), 2.5, 1e-12);  // ramp midpoint
}

TEST(Schedule, BumpAmplitudeSetsThePeak) {
  const Schedule s = paper(3.5);
  EXPECT_DOUBLE_EQ(s.delta_deg(314.0), -3.5);
  EXPECT_NEAR(s.rate_deg(314.0), 0.0, 1e-12);  // the peak is a minimum
  EXPECT_LT(s.delta_deg(313.0), s.delta_deg(300.0));
}

TEST(Schedule, ValueAndRateAreContinuousAtEverySegmentJoint) {
  const Schedule s = paper(3.0);
  constexpr double kEps = 1e-9;
  for (const ScheduleSegment& seg : s.segments()) {
    if (std::isinf(seg.tau_end)) continue;
    const double t = seg.tau_end;
    EXPECT_NEAR(s.delta_deg(t - kEps), s.delta_deg(t + kEps), 1e-8) << "at tau " << t;
    EXPECT_NEAR(s.rate_deg(t - kEps), s.rate_deg(t + kEps), 1e-8) << "at tau " << t;
    EXPECT_NEAR(s.rate_deg(t), 0.0, 1e-12) << "at tau " << t;
  }
}

TEST(Schedule, RateIsTheDerivativeOfDelta) {
  const Schedule s = paper(3.0);
  constexpr double kH = 1e-5;
  for (double tau : {30.0, 40.0, 50.0, 160.0, 170.0, 295.0, 314.0, 330.0}) {
    const double fd = (s.delta_deg(tau + kH) - s.delta_deg(tau - kH)) / (2.0 * kH);
    EXPECT_NEAR(s.rate_deg(tau), fd, 1e-8) << "at tau " << tau;
    EXPECT_NE(s.rate_deg(tau), 0.0);
  }
  // Signs: rising ramp, falling ramp, bump going down then up.
  EXPECT_GT(s.rate_deg(40.0), 0.0);
  EXPECT_LT(s.rate_deg(170.0), 0.0);
  EXPECT_LT(s.rate_deg(300.0), 0.0);
  EXPECT_GT(s.rate_deg(330.0), 0.0);
}

TEST(Schedule, NoneIsZeroEverywhere) {
  ScheduleSettings settings;
  settings.preset = "none";
  const Schedule s(settings);
  for (double tau : {0.0, 40.0, 314.0, 1000.0}) {
    EXPECT_EQ(s.delta_deg(tau), 0.0);
    EXPECT_EQ(s.rate_deg(tau), 0.0);
  }
}

TEST(Schedule, CustomSegmentsAreReproducedAndTheLastValueHeld) {
  ScheduleSettings settings;
  settings.preset = "custom";
  settings.segments = {{SegmentKind::kRamp, 0.0, 10.0, 1.0, -2.0, 0.0},
                       {SegmentKind::kHold, 10.0, 20.0, -2.0, -2.0, 0.0},
                       {SegmentKind::kBump, 20.0, 30.0, -2.0, -2.0, 4.0},
                       {SegmentKind::kRamp, 30.0, 40.0, -2.0, 7.0, 0.0}};
  const Schedule s(settings);
  EXPECT_EQ(s.segments(), settings.segments);
  EXPECT_DOUBLE_EQ(s.delta_deg(0.0), 1.0);
  EXPECT_DOUBLE_EQ(s.delta_deg(2.5), 1.0 - 3.0 * (1.0 - std::cos(std::numbers::pi / 4.0)) / 2.0);
  EXPECT_DOUBLE_EQ(s.delta_deg(15.0), -2.0);
  EXPECT_DOUBLE_EQ(s.delta_deg(25.0), -6.0);
  EXPECT_DOUBLE_EQ(s.delta_deg(40.0), 7.0);
  EXPECT_DOUBLE_EQ(s.delta_deg(55.0), 7.0);
  EXPECT_EQ(s.rate_deg(55.0), 0.0);
  EXPECT_NE(s.describe().find("custom: ramp 1 -> -2 [0, 10]"), std::string::npos) << s.describe();
}

TEST(Schedule, RejectsUnknownPresetAndEmptyCustom) {
  ScheduleSettings settings;
  settings.preset = "wobble";
  EXPECT_THROW(Schedule{settings}, std::invalid_argument);
  settings.preset = "custom";
  EXPECT_THROW(Schedule{settings}, std::invalid_argument);
}

TEST(Roll, ConstantOfTheDefaultModel) {
  EXPECT_NEAR(roll_constant(MotionSettings{}), 0.74531, 5e-6);
}

TEST(Roll, PrescribedAndFixedMotions) {
  MotionSettings m;
  m.coupling = CouplingKind::kPrescribed;
  m.phi0_deg = 10.0;
  m.amplitude_deg = 20.0;
  m.reduced_frequency = 0.3;
  constexpr double kRad = std::numbers::pi / 180.0;
  const RollState s = prescribed_state(m, 2.0);
  EXPECT_DOUBLE_EQ(s.phi, (10.0 + 20.0 * std::sin(0.6)) * kRad);
  EXPECT_DOUBLE_EQ(s.rate, 20.0 * kRad * 0.3 * std::cos(0.6));
  m.coupling = CouplingKind::kFixed;
  EXPECT_EQ(prescribed_state(m, 2.0), (RollState{10.0 * kRad, 0.0}));
  EXPECT_THROW(make_roll_integrator(m), std::invalid_argument);
  m.coupling = CouplingKind::kBdf2;
  EXPECT_THROW(prescribed_state(m, 2.0), std::invalid_argument);
}

TEST(Roll, HistoryShiftsLevelsAndCompares) {
  const RollHistory h0 = start_history({0.1, 0.2}, 0.3);
  EXPECT_FALSE(h0.has_prev);
  const RollHistory h1 = advance(h0, {0.4, 0.5}, 0.6);
  EXPECT_EQ(h1, (RollHistory{{0.4, 0.5}, 0.6, {0.1, 0.2}, 0.3, true}));
  EXPECT_FALSE(h1 == h0);
}

TEST(Roll, TransferMatrixIsExactForLinearRollMoment) {
  const double k = 0.74531;
  const double a = 0.013, b = -0.0021, tau_n = 3.0, dtau = 1.7;
  const RollIntegrator tm(CouplingKind::kTransferMatrix, k);
  EXPECT_FALSE(tm.strongly_coupled());
  const RollHistory h = start_history({0.2, -0.05}, a + b * tau_n);
  const RollState s = tm.update(h, a + b * (tau_n + dtau), dtau);
  // phi'' = K (cl_n + b t) from t = 0 integrated twice.
  const double cl_n = a + b * tau_n;
  const double phi =
      0.2 - 0.05 * dtau + k * (cl_n * dtau * dtau / 2.0 + b * dtau * dtau * dtau / 6.0);
  const double rate = -0.05 + k * (cl_n * dtau + b * dtau * dtau / 2.0);
  EXPECT_NEAR(s.phi, phi, 1e-15);
  EXPECT_NEAR(s.rate, rate, 1e-15);
}

TEST(Roll, PredictExtrapolatesTheRollMoment) {
  const RollIntegrator trap(CouplingKind::kTrapezoidal, 0.7);
  const RollHistory first = start_history({0.0, 0.0}, 0.1);
  EXPECT_EQ(trap.predict(first, 0.5), trap.update(first, 0.1, 0.5));
  const RollHistory h = advance(first, {0.01, 0.02}, 0.3);
  EXPECT_EQ(trap.predict(h, 0.5), trap.update(h, 0.5, 0.5));
}

// A linear aerodynamic model C_l = -k phi - c phi' + e delta(tau), delta in degrees.
constexpr double kStiffness = 0.05;
constexpr double kDamping = 0.02;
constexpr double kElevon = 0.01;
constexpr double kK = 0.74531;
constexpr double kTauEnd = 40.0;
constexpr double kCoarse = 0.5;
const RollState kStart{0.1, 0.0};

double delta_of(double tau) { return 5.0 * std::sin(0.2 * tau); }

double model_cl(const RollState& s, double tau) {
  return -kStiffness * s.phi - kDamping * s.rate + kElevon * delta_of(tau);
}

// phi at tau = 0, kCoarse, 2 kCoarse, ..., kTauEnd from RK4 with a step 500 times finer.
std::vector<double> reference_phi() {
  constexpr int kSub = 500;
  const double h = kCoarse / kSub;
  const auto rhs = [](const RollState& s, double tau) {
    return RollState{s.rate, kK * model_cl(s, tau)};
  };
  const auto axpy = [](const RollState& s, double a, const RollState& d) {
    return RollState{s.phi + a * d.phi, s.rate + a * d.rate};
  };
  std::vector<double> out{kStart.phi};
  RollState s = kStart;
  double tau = 0.0;
  const int steps = static_cast<int>(std::lround(kTauEnd / kCoarse));
  for (int n = 0; n < steps; ++n) {
    for (int m = 0; m < kSub; ++m) {
      const RollState k1 = rhs(s, tau);
      const RollState k2 = rhs(axpy(s, h / 2.0, k1), tau + h / 2.0);
      const RollState k3 = rhs(axpy(s, h / 2.0, k2), tau + h / 2.0);
      const RollState k4 = rhs(axpy(s, h, k3), tau + h);
      s.phi += h / 6.0 * (k1.phi + 2.0 * k2.phi + 2.0 * k3.phi + k4.phi);
      s.rate += h / 6.0 * (k1.rate + 2.0 * k2.rate + 2.0 * k3.rate + k4.rate);
      tau = (n * kSub + m + 1) * h;
    }
    out.push_back(s.phi);
  }
  return out;
}

// The largest phi error at the coarse times with dtau = kCoarse / refine. Strongly coupled, or
// `iterate_loose`: update() repeated to a fixed point within each step, as the pseudo-time
// loop does. Otherwise the staggered use: C_l^{n+1} from the predicted state, one update().
double max_phi_error(CouplingKind coupling,
                     int refine,
                     bool iterate_loose,
                     const std::vector<double>& ref) {
  const RollIntegrator integrator(coupling, kK);
  const double dtau = kCoarse / refine;
  RollHistory h = start_history(kStart, model_cl(kStart, 0.0));
  double error = 0.0;
  const int steps = static_cast<int>(std::lround(kTauEnd / dtau));
  for (int n = 1; n <= steps; ++n) {
    const double tau = n * dtau;
    RollState s = integrator.predict(h, dtau);
    double cl = model_cl(s, tau);
    if (integrator.strongly_coupled() || iterate_loose) {
      for (int it = 0; it < 100; ++it) {
        s = integrator.update(h, cl, dtau);
        const double cl_new = model_cl(s, tau);
        const bool converged = std::abs(cl_new - cl) < 1e-15;
        cl = cl_new;
        if (converged) break;
      }
    } else {
      s = integrator.update(h, cl, dtau);
      cl = model_cl(s, tau);
    }
    h = advance(h, s, cl);
    if (n % refine == 0) error = std::max(error, std::abs(s.phi - ref[n / refine]));
  }
  return error;
}

void expect_second_order(CouplingKind coupling, bool iterate_loose) {
  const std::vector<double> ref = reference_phi();
  const double e1 = max_phi_error(coupling, 1, iterate_loose, ref);
  const double e2 = max_phi_error(coupling, 2, iterate_loose, ref);
  const double e4 = max_phi_error(coupling, 4, iterate_loose, ref);
  const double order_12 = std::log2(e1 / e2);
  const double order_24 = std::log2(e2 / e4);
  // Printed so that a run shows the measured orders, not only pass or fail.
  std::printf("  errors %.3e %.3e %.3e  orders %.3f %.3f\n", e1, e2, e4, order_12, order_24);
  // Convergence at a rate says little if the errors are not small against the motion.
  double peak = 0.0;
  for (double phi : ref) peak = std::max(peak, std::abs(phi));
  EXPECT_LT(e1, 0.05 * peak);
  EXPECT_GE(order_12, 1.8);
  EXPECT_GE(order_24, 1.8);
}

TEST(Roll, TrapezoidalIsSecondOrderAgainstTheLinearModel) {
  expect_second_order(CouplingKind::kTrapezoidal, false);
}

TEST(Roll, Bdf2IsSecondOrderAgainstTheLinearModel) {
  expect_second_order(CouplingKind::kBdf2, false);
}

TEST(Roll, TransferMatrixIteratedIsSecondOrderAgainstTheLinearModel) {
  expect_second_order(CouplingKind::kTransferMatrix, true);
}

TEST(Roll, TransferMatrixStaggeredIsSecondOrderAgainstTheLinearModel) {
  expect_second_order(CouplingKind::kTransferMatrix, false);
}

}  // namespace
}  // namespace rollsim::dynamics
