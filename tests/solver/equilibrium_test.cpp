// SPDX-License-Identifier: MIT
#include "dynamics/equilibrium.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "dynamics/schedule.hpp"

namespace rollsim::dynamics {
namespace {

using flow::StepRecord;

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

struct Breakdown {
  std::optional<double> port;
  std::optional<double> starboard;
};

// Records every dtau from 0 to tau_end of phi(tau) [deg], its rate by central differences in
// rad per unit tau, delta(tau) and the breakdown positions.
std::vector<StepRecord> history(
    double tau_end,
    const std::function<double(double)>& phi,
    const std::function<double(double)>& delta = [](double) { return 0.0; },
    const std::function<Breakdown(double)>& breakdown = [](double) { return Breakdown{}; },
    double dtau = 0.5) {
  std::vector<StepRecord> h;
  constexpr double kH = 1e-5;
  for (int n = 0; n * dtau <= tau_end + 1e-9; ++n) {
    const double tau = n * dtau;
    StepRecord r;
    r.step = n;
    r.tau = tau;
    r.phi_deg = phi(tau);
    r.dphi_dtau = (phi(tau + kH) - phi(tau - kH)) / (2.0 * kH) * kRadPerDeg;
    r.delta_deg = delta(tau);
    const Breakdown b = breakdown(tau);
    r.breakdown_port_x = b.port;
    r.breakdown_starboard_x = b.starboard;
    h.push_back(r);
  }
  return h;
}

double damped(double tau) { return 5.0 + 8.0 * std::exp(-0.05 * tau) * std::cos(0.4 * tau + 0.3); }

TEST(Equilibrium, NamesAreTheServiceStrings) {
  EXPECT_EQ(to_string(Classification::kSettled), "settled");
  EXPECT_EQ(to_string(Classification::kConverging), "converging");
  EXPECT_EQ(to_string(Classification::kDiverging), "diverging");
  EXPECT_EQ(to_string(Classification::kDeparted), "departed");
  EXPECT_EQ(to_string(Classification::kUndetermined), "undetermined");
  EXPECT_EQ(to_string(Branch::kSymmetric), "symmetric");
  EXPECT_EQ(to_string(Branch::kPortBurst), "port-burst");
  EXPECT_EQ(to_string(Branch::kStarboardBurst), "starboard-burst");
  EXPECT_EQ(to_string(Branch::kBothBurst), "both-burst");
  EXPECT_EQ(to_string(Branch::kTrimmed), "trimmed");
  EXPECT_EQ(to_string(Branch::kUnknown), "unknown");
  EXPECT_EQ(to_string(OutcomeKind::kHold), "hold");
  EXPECT_EQ(to_string(OutcomeKind::kEnd), "end");
}

// Positive phi lowers the port wing into the wind: the port vortex bursts (testcase.md 7).
TEST(Equilibrium, ConstantRollWithPortBreakdownIsSettledOnThePortBurstBranch) {
  const auto h = history(
      100.0,
      [](double) { return 12.0; },
      [](double) { return 0.0; },
      [](double) {
        return Breakdown{0.55, std::nullopt};
      });
  const std::vector<Outcome> out = classify_equilibria(h, {});
  ASSERT_EQ(out.size(), 1u);
  const Outcome& o = out[0];
  EXPECT_EQ(o.kind, OutcomeKind::kEnd);
  EXPECT_EQ(o.segment, -1);
  EXPECT_DOUBLE_EQ(o.tau_start, 40.0);
  EXPECT_DOUBLE_EQ(o.tau_end, 100.0);
  EXPECT_EQ(o.samples, 121);
  EXPECT_EQ(o.classification, Classification::kSettled) << o.rule;
  ASSERT_TRUE(o.phi_eq_deg);
  EXPECT_NEAR(*o.phi_eq_deg, 12.0, 1e-12);
  EXPECT_EQ(o.max_rate, 0.0);
  EXPECT_EQ(o.amplitude_deg, 0.0);
  EXPECT_FALSE(o.fit);
  EXPECT_EQ(o.branch, Branch::kPortBurst) << o.rule;
  ASSERT_TRUE(o.breakdown_port_x);
  EXPECT_NEAR(*o.breakdown_port_x, 0.55, 1e-12);
  EXPECT_FALSE(o.breakdown_starboard_x);
  EXPECT_NE(o.rule.find("settled: max |dphi/dtau| 0 <= 0.001"), std::string::npos) << o.rule;
  EXPECT_NE(o.rule.find("port breaks down at 0.55"), std::string::npos) << o.rule;
}

TEST(Equilibrium, MirroredRollIsStarboardBurstAndConflictingSidesAreUnknown) {
  const auto starboard = history(
      100.0,
      [](double) { return -12.0; },
      [](double) { return 0.0; },
      [](double) {
        return Breakdown{0.9, 0.5};
      });
  const Outcome s = classify_equilibria(starboard, {}).back();
  EXPECT_EQ(s.classification, Classification::kSettled);
  EXPECT_EQ(s.branch, Branch::kStarboardBurst) << s.rule;

  const auto conflict = history(
      100.0,
      [](double) { return 12.0; },
      [](double) { return 0.0; },
      [](double) {
        return Breakdown{std::nullopt, 0.5};
      });
  const Outcome c = classify_equilibria(conflict, {}).back();
  EXPECT_EQ(c.branch, Branch::kUnknown) << c.rule;
  EXPECT_NE(c.rule.find("opposite sides"), std::string::npos) << c.rule;
}

TEST(Equilibrium, WithoutBreakdownTheBranchIsJudgedFromPhiAlone) {
  const Outcome burst = classify_equilibria(history(100.0, [](double) { return 10.0; }), {}).back();
  EXPECT_EQ(burst.branch, Branch::kPortBurst);
  EXPECT_NE(burst.rule.find("judged from phi alone"), std::string::npos) << burst.rule;
  const Outcome sym = classify_equilibria(history(100.0, [](double) { return 0.3; }), {}).back();
  EXPECT_EQ(sym.branch, Branch::kSymmetric) << sym.rule;
  // Symmetric breakdown on both sides with phi near 0 is still symmetric.
  const auto both = history(
      100.0,
      [](double) { return -0.3; },
      [](double) { return 0.0; },
      [](double) {
        return Breakdown{0.7, 0.72};
      });
  EXPECT_EQ(classify_equilibria(both, {}).back().branch, Branch::kSymmetric);
}

// Both cores burst, the windward one further upstream, at a small roll angle: the state the
// 2 deg bump leaves the Roe-MUSCL wing in on paper (phi 2.72, port 0.618, starboard 0.708 c_r)
// is neither the symmetric one nor the one-sided burst equilibrium. Past symmetric_tolerance
// the roll angle names the side, whatever bursts.
TEST(Equilibrium, BothCoresBurstApartNearZeroIsTheBothBurstBranch) {
  const auto at = [](double phi, std::optional<double> port, std::optional<double> starboard) {
    return classify_equilibria(history(
                                   100.0,
                                   [phi](double) { return phi; },
                                   [](double) { return 0.0; },
                                   [port, starboard](double) {
                                     return Breakdown{port, starboard};
                                   }),
                               {})
        .back();
  };
  const Outcome up = at(2.72, 0.618, 0.708);
  EXPECT_EQ(up.branch, Branch::kBothBurst) << up.rule;
  EXPECT_NE(up.rule.find("branch both-burst: |phi_eq| 2.72 deg < 5 deg; port breaks down "
                         "upstream: port 0.618, starboard 0.708"),
            std::string::npos)
      << up.rule;
  EXPECT_EQ(at(-2.72, 0.708, 0.618).branch, Branch::kBothBurst);
  EXPECT_EQ(at(9.4, 0.52, 0.9).branch, Branch::kPortBurst);
  EXPECT_EQ(at(-9.4, 0.9, 0.52).branch, Branch::kStarboardBurst);
  EXPECT_EQ(at(2.72, 0.618, 0.66).branch, Branch::kSymmetric);  // within breakdown_tolerance
  EXPECT_EQ(at(2.72, 0.618, std::nullopt).branch, Branch::kPortBurst);
}

TEST(Equilibrium, DampedOscillationConvergesAndTheFitRecoversItsParameters) {
  const auto h = history(100.0, damped);
  const Outcome o = classify_equilibria(h, {}).back();
  EXPECT_EQ(o.classification, Classification::kConverging) << o.rule;
  ASSERT_TRUE(o.phi_eq_deg);
  EXPECT_NEAR(*o.phi_eq_deg, 5.0, 0.05);
  ASSERT_TRUE(o.fit);
  EXPECT_NEAR(o.fit->frequency, 0.4, 0.004);
  EXPECT_NEAR(o.fit->damping, 0.05, 0.0025);
  // A at the window's start (tau 40) and the phase there.
  EXPECT_NEAR(o.fit->amplitude_deg, 8.0 * std::exp(-0.05 * 40.0), 1e-3);
  EXPECT_NEAR(std::remainder(o.fit->phase - (0.4 * 40.0 + 0.3), 2.0 * std::numbers::pi), 0.0, 1e-3);
  EXPECT_GT(o.fit->r_squared, 0.9999);
  EXPECT_LT(o.fit->phi_eq_stderr, 1e-3);
  EXPECT_NE(o.rule.find("converging: "), std::string::npos) << o.rule;
}

// Less than a half cycle in the window: the aperiodic limit of the model is fitted.
TEST(Equilibrium, AperiodicApproachConvergesWithoutAFrequency) {
  const auto h = history(100.0, [](double t) { return -10.0 + 5.0 * std::exp(-0.02 * t); });
  const Outcome o = classify_equilibria(h, {}).back();
  EXPECT_EQ(o.classification, Classification::kConverging) << o.rule;
  ASSERT_TRUE(o.phi_eq_deg);
  EXPECT_NEAR(*o.phi_eq_deg, -10.0, 0.05);
  ASSERT_TRUE(o.fit);
  EXPECT_EQ(o.fit->frequency, 0.0);
  EXPECT_NEAR(o.fit->damping, 0.02, 1e-3);
  EXPECT_EQ(o.branch, Branch::kStarboardBurst) << o.rule;
}

TEST(Equilibrium, GrowingOscillationDiverges) {
  const auto h =
      history(100.0, [](double t) { return -3.0 + 0.5 * std::exp(0.03 * t) * std::cos(0.4 * t); });
  const Outcome o = classify_equilibria(h, {}).back();
  EXPECT_EQ(o.classification, Classification::kDiverging) << o.rule;
  EXPECT_FALSE(o.phi_eq_deg);
  ASSERT_TRUE(o.fit);
  EXPECT_NEAR(o.fit->damping, -0.03, 1e-4);
  EXPECT_EQ(o.branch, Branch::kUnknown);
}

// Growth that the damped model cannot fit: a sawtooth-like oscillation whose half-cycle peaks
// grow linearly (not exponentially) about a drifting mean would be fit poorly; the peak rule
// still sees growth.
TEST(Equilibrium, GrowingPeaksDivergeWithoutAnAcceptableFit) {
  const auto h = history(100.0, [](double t) {
    const double c = std::cos(0.4 * t);
    return (1.0 + 0.1 * t) * c * c * c;
  });
  const Outcome o = classify_equilibria(h, {}).back();
  EXPECT_EQ(o.classification, Classification::kDiverging) << o.rule;
  EXPECT_NE(o.rule.find("half-cycle peaks"), std::string::npos) << o.rule;
}

TEST(Equilibrium, AutorotationPastTheRangeHasDeparted) {
  const auto h = history(100.0, [](double t) { return 10.0 + 0.05 * t * t; });
  const Outcome o = classify_equilibria(h, {}).back();
  EXPECT_EQ(o.classification, Classification::kDeparted) << o.rule;
  EXPECT_FALSE(o.phi_eq_deg);
  EXPECT_EQ(o.branch, Branch::kUnknown);
  EXPECT_NE(o.rule.find("autorotation"), std::string::npos) << o.rule;
  EXPECT_NE(o.rule.find("passes 90 deg"), std::string::npos) << o.rule;
}

TEST(Equilibrium, PaperScheduleHasOneOutcomePerHoldReachedAndTheEnd) {
  const Schedule schedule{ScheduleSettings{}};
  EXPECT_EQ(schedule.segments(), paper_schedule(3.0));
  const auto phi = [](double t) {
    if (t < 52.4) return 0.0;
    if (t < 183.0) return 6.0 + 4.0 * std::exp(-0.08 * (t - 52.4)) * std::cos(0.4 * (t - 52.4));
    if (t < 340.0) return 10.0 + 3.0 * std::exp(-0.08 * (t - 183.0)) * std::cos(0.4 * (t - 183.0));
    return 2.0 * std::exp(-0.08 * (t - 340.0)) * std::cos(0.4 * (t - 340.0));
  };
  const auto breakdown = [](double t) {
    return t >= 183.0 && t < 340.0 ? Breakdown{0.6, std::nullopt} : Breakdown{};
  };
  const auto delta = [&](double t) { return schedule.delta_deg(t); };
  const std::vector<Outcome> out =
      classify_equilibria(history(400.0, phi, delta, breakdown), schedule.segments());

  // Holds 0, 2, 4 and 6 of the seven segments, then the end.
  ASSERT_EQ(out.size(), 5u);
  const int holds[] = {0, 2, 4, 6};
  for (int k = 0; k < 4; ++k) {
    const Outcome& o = out[k];
    const ScheduleSegment& seg = schedule.segments()[holds[k]];
    EXPECT_EQ(o.kind, OutcomeKind::kHold);
    EXPECT_EQ(o.segment, holds[k]);
    EXPECT_GE(o.tau_start, seg.tau_start);
    EXPECT_LE(o.tau_end, seg.tau_end);
    EXPECT_LT(o.tau_start, o.tau_end);
    EXPECT_EQ(o.delta_deg, seg.delta_start_deg);
  }
  EXPECT_DOUBLE_EQ(out[1].tau_start, (52.4 + 157.0) / 2.0);  // the last half of the hold
  EXPECT_DOUBLE_EQ(out[1].tau_end, 157.0);
  EXPECT_DOUBLE_EQ(out[3].tau_start, 370.0);  // the open last hold ends with the history
  EXPECT_DOUBLE_EQ(out[3].tau_end, 400.0);
  EXPECT_EQ(out[4].kind, OutcomeKind::kEnd);
  EXPECT_EQ(out[4].segment, -1);
  EXPECT_DOUBLE_EQ(out[4].tau_start, 340.0);
  EXPECT_DOUBLE_EQ(out[4].tau_end, 400.0);

  const double targets[] = {0.0, 6.0, 10.0, 0.0, 0.0};
  const Branch branches[] = {Branch::kSymmetric,
                             Branch::kTrimmed,
                             Branch::kPortBurst,
                             Branch::kSymmetric,
                             Branch::kSymmetric};
  for (int k = 0; k < 5; ++k) {
    const Outcome& o = out[k];
    EXPECT_TRUE(o.classification == Classification::kSettled ||
                o.classification == Classification::kConverging)
        << k << ": " << o.rule;
    ASSERT_TRUE(o.phi_eq_deg) << k;
    EXPECT_NEAR(*o.phi_eq_deg, targets[k], 0.05) << k << ": " << o.rule;
    EXPECT_EQ(o.branch, branches[k]) << k << ": " << o.rule;
  }
  EXPECT_NE(out[1].rule.find("branch trimmed: max |delta| 5 deg > 0.1 deg"), std::string::npos)
      << out[1].rule;
  ASSERT_TRUE(out[2].breakdown_port_x);
  EXPECT_NEAR(*out[2].breakdown_port_x, 0.6, 1e-12);

  // A history that stops in the hold at +5 deg reaches holds 0 and 2 only.
  const std::vector<Outcome> part =
      classify_equilibria(history(120.0, phi, delta, breakdown), schedule.segments());
  ASSERT_EQ(part.size(), 3u);
  EXPECT_EQ(part[1].segment, 2);
  EXPECT_DOUBLE_EQ(part[1].tau_end, 120.0);
  EXPECT_DOUBLE_EQ(part[1].tau_start, (52.4 + 120.0) / 2.0);
  EXPECT_EQ(part[2].kind, OutcomeKind::kEnd);
}

// Uniform noise in [-1, 1] deg about 3 deg, from the raw mt19937 stream (its output is
// specified; std::uniform_real_distribution's is not).
TEST(Equilibrium, NoiseAndShortHistoriesAreUndeterminedAndSayWhy) {
  std::mt19937 rng(12345);
  std::vector<StepRecord> noise = history(100.0, [](double) { return 0.0; });
  for (StepRecord& r : noise) {
    r.phi_deg = 3.0 + 2.0 * (static_cast<double>(rng()) / 4294967295.0) - 1.0;
    r.dphi_dtau = 0.01;
  }
  const Outcome o = classify_equilibria(noise, {}).back();
  EXPECT_EQ(o.classification, Classification::kUndetermined) << o.rule;
  EXPECT_FALSE(o.phi_eq_deg);
  EXPECT_EQ(o.branch, Branch::kUnknown);
  EXPECT_NE(o.rule.find("poor fit: R^2"), std::string::npos) << o.rule;
  EXPECT_TRUE(o.fit);

  const Outcome s = classify_equilibria(history(4.0, damped), {}).back();
  EXPECT_EQ(s.classification, Classification::kUndetermined);
  EXPECT_EQ(s.samples, 9);
  EXPECT_NE(s.rule.find("too few samples: 9 < 20"), std::string::npos) << s.rule;
  EXPECT_FALSE(s.fit);
}

TEST(Equilibrium, SettingsRefuseNegativeTolerancesNamingTheField) {
  EXPECT_NO_THROW(EquilibriumSettings{}.validate());
  EquilibriumSettings s;
  s.rate_tolerance = -1e-3;
  try {
    s.validate();
    FAIL() << "accepted a negative rate_tolerance";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("rate_tolerance: ", 0), 0u) << e.what();
  }
  EquilibriumSettings a;
  a.amplitude_tolerance = -0.5;
  EXPECT_THROW(classify_equilibria(history(10.0, damped), {}, a), std::invalid_argument);
  EquilibriumSettings f;
  f.hold_window_fraction = 1.5;
  EXPECT_THROW(f.validate(), std::invalid_argument);
}

TEST(Equilibrium, HistoryOutOfOrderIsRefusedAndEmptyHasNoOutcomes) {
  std::vector<StepRecord> h = history(10.0, damped);
  std::swap(h[3], h[4]);
  EXPECT_THROW(classify_equilibria(h, {}), std::invalid_argument);
  EXPECT_TRUE(classify_equilibria({}, paper_schedule(3.0)).empty());
}

TEST(Equilibrium, ClassifyingTwiceGivesIdenticalOutcomes) {
  const Schedule schedule{ScheduleSettings{}};
  const auto h = history(
      400.0,
      [](double t) { return damped(t) + 0.01 * std::sin(3.1 * t); },
      [&](double t) { return schedule.delta_deg(t); });
  const std::vector<Outcome> first = classify_equilibria(h, schedule.segments());
  const std::vector<Outcome> second = classify_equilibria(h, schedule.segments());
  ASSERT_EQ(first.size(), 5u);
  EXPECT_EQ(first, second);
  for (std::size_t k = 0; k < first.size(); ++k) EXPECT_EQ(first[k].rule, second[k].rule);
}

}  // namespace
}  // namespace rollsim::dynamics
