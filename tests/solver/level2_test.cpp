// SPDX-License-Identifier: MIT
#include "dynamics/level2.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "dynamics/schedule.hpp"

namespace rollsim::dynamics {
namespace {

constexpr double kRad = std::numbers::pi / 180.0;
constexpr double kK = 0.74531;  // the case's roll constant

// A table whose two sweeps are the same function of phi [rad], sampled at nodes_deg.
AeroTable single_valued_table(const std::vector<double>& nodes_deg,
                              const std::function<double(double)>& cl,
                              double cl_delta,
                              double clp) {
  AeroTable t;
  t.phi_deg = nodes_deg;
  t.clp = clp;
  for (double phi : nodes_deg) {
    t.up.cl.push_back(cl(phi * kRad));
    t.up.cl_delta.push_back(cl_delta);
  }
  t.down = t.up;
  return t;
}

std::vector<double> nodes(double from, double to, double step) {
  std::vector<double> phi;
  for (int i = 0; from + i * step <= to + 1e-9; ++i) phi.push_back(from + i * step);
  return phi;
}

// Two loops mirroring each other, like alpha 17 deg: for phi >= 0 the port vortex is intact
// (C_l = -0.3 phi) below 4 deg on both sweeps and up to 20 deg on the up sweep; burst
// (C_l = -0.3 (phi - 10 deg)) above 20 deg on both and down to 4 deg on the down sweep. So the
// down sweep alone has the stable +10 deg equilibrium (and the unstable 5 deg one between
// nodes 4 and 6); mirrored, up(-phi) = -down(phi), the up sweep alone has -10 deg.
constexpr double kStiffness = 0.3;  // -dC_l/dphi [per rad]
constexpr double kClDelta = 1.2;    // per rad; delta = 5 deg trims the burst flow at 30 deg
constexpr double kClp = -0.6;

double intact(double phi_deg) { return -kStiffness * phi_deg * kRad; }
double burst(double phi_deg) { return -kStiffness * (phi_deg - 10.0) * kRad; }
double up_positive(double phi_deg) { return phi_deg >= 20.0 ? burst(phi_deg) : intact(phi_deg); }
double down_positive(double phi_deg) { return phi_deg > 4.0 ? burst(phi_deg) : intact(phi_deg); }

AeroTable hysteresis_table() {
  AeroTable t;
  t.phi_deg = nodes(-40.0, 40.0, 2.0);
  t.clp = kClp;
  for (double phi : t.phi_deg) {
    t.up.cl.push_back(phi >= 0.0 ? up_positive(phi) : -down_positive(-phi));
    t.down.cl.push_back(phi >= 0.0 ? down_positive(phi) : -up_positive(-phi));
  }
  t.up.cl_delta.assign(t.phi_deg.size(), kClDelta);
  t.down.cl_delta = t.up.cl_delta;
  return t;
}

TEST(Level2Interpolation, ReproducesNodesIsLinearBetweenAndClampsOutside) {
  const std::vector<double> phi = {-10.0, 0.0, 10.0, 30.0};
  const TableBranch b{{1.0, -2.0, 4.0, 0.0}, {0.5, 0.1, -0.3, 2.0}};
  for (std::size_t i = 0; i < phi.size(); ++i) {
    EXPECT_EQ(interpolate(phi, b, phi[i]).cl, b.cl[i]);
    EXPECT_EQ(interpolate(phi, b, phi[i]).cl_delta, b.cl_delta[i]);
  }
  EXPECT_NEAR(interpolate(phi, b, 5.0).cl, 1.0, 1e-15);
  EXPECT_NEAR(interpolate(phi, b, 5.0).cl_delta, -0.1, 1e-15);
  EXPECT_NEAR(interpolate(phi, b, 10.0 + 20.0 / 3.0).cl, 4.0 - 4.0 / 3.0, 1e-14);
  EXPECT_NEAR(interpolate(phi, b, 10.0 + 20.0 / 3.0).cl_delta, -0.3 + 2.3 / 3.0, 1e-14);
  EXPECT_EQ(interpolate(phi, b, -50.0).cl, 1.0);
  EXPECT_EQ(interpolate(phi, b, -50.0).cl_delta, 0.5);
  EXPECT_EQ(interpolate(phi, b, 100.0).cl, 0.0);
  EXPECT_EQ(interpolate(phi, b, 100.0).cl_delta, 2.0);
}

std::string validation_error(const AeroTable& t) {
  try {
    validate_table(t);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

TEST(Level2Table, ValidateRefusesBadTablesWithTheFieldPath) {
  const AeroTable good = single_valued_table({-10.0, 0.0, 10.0}, intact, 0.1, -0.2);
  EXPECT_NO_THROW(validate_table(good));

  AeroTable t = good;
  t.phi_deg = {0.0};
  t.up = t.down = TableBranch{{0.0}, {0.0}};
  EXPECT_EQ(validation_error(t), "model.table.phi_deg: has 1 values, needs at least 2");
  t = good;
  t.phi_deg[2] = 0.0;
  EXPECT_EQ(validation_error(t),
            "model.table.phi_deg: not strictly increasing at index 2 (0 after 0)");
  t = good;
  t.phi_deg[0] = NAN;
  EXPECT_EQ(validation_error(t), "model.table.phi_deg: not finite at index 0");
  t = good;
  t.up.cl.pop_back();
  EXPECT_EQ(validation_error(t), "model.table.up.cl: has 2 values, phi_deg has 3");
  t = good;
  t.down.cl_delta.push_back(0.0);
  EXPECT_EQ(validation_error(t), "model.table.down.cl_delta: has 4 values, phi_deg has 3");
  t = good;
  t.up.cl_delta[1] = INFINITY;
  EXPECT_EQ(validation_error(t), "model.table.up.cl_delta: not finite at index 1");
  t = good;
  t.clp = NAN;
  EXPECT_EQ(validation_error(t), "model.table.clp: not finite");

  t = good;
  t.up.cl.pop_back();
  EXPECT_THROW(Level2Model(t, false, TableBranchKind::kOutward, 1e-4, kK), std::invalid_argument);
  EXPECT_THROW(hysteresis_loops(good, -1.0), std::invalid_argument);
}

// phi'' = K (-k phi - c phi' + e delta) with delta = d sin(w tau): the level-2 model on a linear
// table against the exact solution (the forced damped oscillation), so the schedule's timing
// inside the step is tested too.
TEST(Level2Rk2, ConvergesAtSecondOrderToTheDampedForcedOscillation) {
  constexpr double k = 0.5, c = 0.2, e = 0.1, d = 5.0 * kRad, w = 0.3;
  constexpr double phi0 = 0.1, rate0 = 0.02, tau_end = 20.0;
  const Level2Model model(single_valued_table(
                              nodes(-60.0, 60.0, 10.0), [](double phi) { return -k * phi; }, e, -c),
                          false,
                          TableBranchKind::kUp,
                          1e-4,
                          kK);
  const std::function<double(double)> delta = [&](double tau) { return d * std::sin(w * tau); };

  // Particular solution Im(X exp(i w tau)), then the homogeneous one for the initial state.
  const std::complex<double> x = kK * e * d / std::complex<double>(kK * k - w * w, kK * c * w);
  const double sigma = 0.5 * kK * c, wd = std::sqrt(kK * k - sigma * sigma);
  const double a = phi0 - x.imag(), b = (rate0 - w * x.real() + sigma * a) / wd;
  const std::complex<double> forced = x * std::exp(std::complex<double>(0.0, w * tau_end));
  const double decay = std::exp(-sigma * tau_end);
  const double cs = std::cos(wd * tau_end), sn = std::sin(wd * tau_end);
  const RollState exact{
      forced.imag() + decay * (a * cs + b * sn),
      w * forced.real() + decay * ((-sigma * a + wd * b) * cs - (sigma * b + wd * a) * sn)};

  std::vector<double> errors;
  for (int steps : {50, 100, 200}) {
    const double dtau = tau_end / steps;
    RollState q{phi0, rate0};
    for (int n = 0; n < steps; ++n) q = rk2_step(model, q, n * dtau, dtau, {}, delta);
    errors.push_back(std::hypot(q.phi - exact.phi, q.rate - exact.rate));
  }
  for (std::size_t i = 1; i < errors.size(); ++i) {
    const double order = std::log2(errors[i - 1] / errors[i]);
    EXPECT_GE(order, 1.9) << "errors " << errors[i - 1] << " -> " << errors[i];
    EXPECT_LE(order, 2.1) << "errors " << errors[i - 1] << " -> " << errors[i];
  }
  EXPECT_LT(errors.back(), 2e-4);
}

// C_l = -a phi + b phi^3: stable at 0, unstable at +-sqrt(a / b).
TEST(Level2Equilibria, CubicTableHasItsZerosWithTheirStability) {
  constexpr double a = 0.1, b = 1.0, e = 0.05;
  const auto cubic = [](double phi) { return -a * phi + b * phi * phi * phi; };
  const AeroTable table = single_valued_table(nodes(-40.0, 40.0, 2.0), cubic, e, 0.0);
  const double root_deg = std::sqrt(a / b) / kRad;  // 18.12 deg

  const std::vector<StaticEquilibrium> eq = static_equilibria(table, 0.0, 1e-4);
  ASSERT_EQ(eq.size(), 9u);  // up, down, outward: the same three zeros
  for (std::size_t i = 0; i < eq.size(); ++i) {
    const StaticEquilibrium& z = eq[i];
    EXPECT_EQ(z.branch, static_cast<EquilibriumBranch>(i / 3));
    EXPECT_FALSE(z.branch_only);
    // Interpolation error of a root: h^2 / 8 max|C_l''| / |C_l'| = 1.5e-3 rad.
    EXPECT_NEAR(z.phi_deg, (static_cast<double>(i % 3) - 1.0) * root_deg, 0.1);
    const TableValue v = interpolate(table.phi_deg, table.up, z.phi_deg);
    EXPECT_NEAR(v.cl, 0.0, 1e-14) << "an exact zero of the interpolant";
  }
  EXPECT_TRUE(eq[1].stable);
  EXPECT_EQ(eq[1].phi_deg, 0.0);
  EXPECT_NEAR(eq[1].slope_per_rad, -a, 0.02 * a);  // the secant over the nodes +-2 deg
  // The roots lie in [-20, -18] and [18, 20] deg: the slope of that segment, near -a + 3 b phi^2.
  const double secant = (cubic(20.0 * kRad) - cubic(18.0 * kRad)) / (2.0 * kRad);
  EXPECT_NEAR(secant, 2.0 * a, 0.2 * 2.0 * a);
  for (const StaticEquilibrium& z : {eq[0], eq[2]}) {
    EXPECT_FALSE(z.stable);
    EXPECT_NEAR(z.slope_per_rad, secant, 1e-12);
  }

  // A positive elevon moment moves the stable zero up, to e delta / a to first order, and both
  // unstable ones down.
  const std::vector<StaticEquilibrium> trimmed = static_equilibria(table, 2.0, 1e-4);
  ASSERT_EQ(trimmed.size(), 9u);
  EXPECT_LT(trimmed[0].phi_deg, eq[0].phi_deg);
  EXPECT_GT(trimmed[1].phi_deg, 0.0);
  EXPECT_NEAR(trimmed[1].phi_deg, e * 2.0 / a, 0.1);
  EXPECT_TRUE(trimmed[1].stable);
  EXPECT_LT(trimmed[2].phi_deg, eq[2].phi_deg);
  const TableValue v = interpolate(table.phi_deg, table.up, trimmed[1].phi_deg);
  EXPECT_NEAR(v.cl + v.cl_delta * 2.0 * kRad, 0.0, 1e-14);
}

TEST(Level2Equilibria, NeutralStretchAndTouchingZeroAreOneZeroEach) {
  AeroTable t;
  t.phi_deg = {-20.0, -10.0, 0.0, 10.0, 20.0, 30.0};
  t.up = {{1.0, 0.0, 0.0, -1.0, 0.0, -2.0}, std::vector<double>(6, 0.0)};
  t.down = t.up;
  const std::vector<StaticEquilibrium> eq = static_equilibria(t, 0.0, 1e-4);
  ASSERT_EQ(eq.size(), 6u);        // twice per sweep, three times with outward
  EXPECT_EQ(eq[0].phi_deg, -5.0);  // the stretch [-10, 0], crossed from + to -
  EXPECT_TRUE(eq[0].stable);
  EXPECT_NEAR(eq[0].slope_per_rad, -2.0 / (30.0 * kRad), 1e-12);
  EXPECT_EQ(eq[1].phi_deg, 20.0);  // touched from below: neutral on one side
  EXPECT_EQ(eq[1].slope_per_rad, 0.0);
  EXPECT_FALSE(eq[1].stable);
}

TEST(Level2Equilibria, OutwardJumpAtZeroIsAZero) {
  AeroTable t;
  t.phi_deg = {-10.0, 0.0, 10.0};
  t.up = {{-1.0, -0.5, -1.0}, std::vector<double>(3, 0.0)};
  t.down = {{1.0, 0.5, 1.0}, std::vector<double>(3, 0.0)};
  const std::vector<StaticEquilibrium> eq = static_equilibria(t, 0.0, 1e-4);
  ASSERT_EQ(eq.size(), 1u);  // neither sweep changes sign; outward jumps from + to - at 0
  EXPECT_EQ(eq[0].branch, EquilibriumBranch::kOutward);
  EXPECT_EQ(eq[0].phi_deg, 0.0);
  EXPECT_EQ(eq[0].slope_per_rad, -INFINITY);
  EXPECT_TRUE(eq[0].stable);
  EXPECT_TRUE(eq[0].branch_only);  // inside the loop (-inf, +inf)
  EXPECT_EQ(branch_name(eq[0].branch), "outward");
  EXPECT_EQ(branch_name(EquilibriumBranch::kUp), "up");
  EXPECT_EQ(branch_name(EquilibriumBranch::kDown), "down");
}

TEST(Level2Equilibria, SweepsThatAgreeWithinTheToleranceMakeNoJumpAtZero) {
  // A converged database's sweeps differ at phi = 0 by round-off only: one stable zero there on
  // the outward branch, not a spurious unstable jump between two.
  AeroTable t;
  t.phi_deg = {-10.0, 0.0, 10.0};
  t.up = {{0.01, 1e-9, -0.01}, std::vector<double>(3, 0.0)};
  t.down = {{0.01, -1e-9, -0.01}, std::vector<double>(3, 0.0)};
  std::vector<StaticEquilibrium> outward;
  for (const StaticEquilibrium& e : static_equilibria(t, 0.0, 1e-4)) {
    if (e.branch == EquilibriumBranch::kOutward) outward.push_back(e);
  }
  ASSERT_EQ(outward.size(), 1u);
  EXPECT_TRUE(outward[0].stable);
  EXPECT_NEAR(outward[0].phi_deg, 0.0, 1e-5);
  // With a loop around 0 the jump is real and stays: outward has the down sweep's zero, the
  // unstable jump and the up sweep's zero.
  EXPECT_EQ(static_equilibria(t, 0.0, 1e-10).size(), 1u + 1u + 3u);
}

TEST(Level2Hysteresis, FindsTheTwoLoopsAndTheirBranchOnlyEquilibria) {
  const AeroTable table = hysteresis_table();
  const std::vector<HysteresisLoop> loops = hysteresis_loops(table, 1e-4);
  ASSERT_EQ(loops.size(), 2u);
  EXPECT_EQ(loops[0].phi_low_deg, -20.0);
  EXPECT_EQ(loops[0].phi_high_deg, -4.0);
  EXPECT_EQ(loops[1].phi_low_deg, 4.0);
  EXPECT_EQ(loops[1].phi_high_deg, 20.0);
  for (const HysteresisLoop& loop : loops) {
    EXPECT_NEAR(loop.max_cl_difference, kStiffness * 10.0 * kRad, 1e-12);
  }
  EXPECT_TRUE(hysteresis_loops(table, 1.0).empty());

  // Stable zeros: 0 on every branch, +10 on down only, -10 on up only, none on outward.
  std::vector<std::pair<EquilibriumBranch, double>> stable_branch_only;
  for (const StaticEquilibrium& z : static_equilibria(table, 0.0, 1e-4)) {
    if (!z.stable) {
      EXPECT_NEAR(std::abs(z.phi_deg), 5.0, 1e-12);  // the saddles
    } else if (z.branch_only) {
      stable_branch_only.emplace_back(z.branch, z.phi_deg);
    } else {
      EXPECT_NEAR(z.phi_deg, 0.0, 1e-12);
    }
  }
  ASSERT_EQ(stable_branch_only.size(), 2u);
  EXPECT_EQ(stable_branch_only[0].first, EquilibriumBranch::kUp);
  EXPECT_NEAR(stable_branch_only[0].second, -10.0, 1e-12);
  EXPECT_EQ(stable_branch_only[1].first, EquilibriumBranch::kDown);
  EXPECT_NEAR(stable_branch_only[1].second, 10.0, 1e-12);
}

// An elevon excursion (+5 deg hold, back to 0) rolls the wing beyond the port loop's high end;
// with memory it stays on the down sweep and settles at +10 deg, without it returns to 0.
TEST(Level2Hysteresis, ElevonExcursionLeavesOnlyTheHysteresisModelAtPlusTen) {
  ScheduleSettings settings;
  settings.preset = "custom";
  settings.segments = {{SegmentKind::kHold, 0.0, 10.0, 0.0, 0.0, 0.0},
                       {SegmentKind::kRamp, 10.0, 35.0, 0.0, 5.0, 0.0},
                       {SegmentKind::kHold, 35.0, 120.0, 5.0, 5.0, 0.0},
                       {SegmentKind::kRamp, 120.0, 145.0, 5.0, 0.0, 0.0},
                       {SegmentKind::kHold, 145.0, 300.0, 0.0, 0.0, 0.0}};
  const Schedule schedule(settings);
  const std::function<double(double)> delta = [&](double tau) {
    return schedule.delta_deg(tau) * kRad;
  };

  struct Run {
    RollState end;
    double max_phi_deg = 0.0;
  };
  const auto run = [&](bool hysteresis) {
    const Level2Model model(hysteresis_table(), hysteresis, TableBranchKind::kOutward, 1e-4, kK);
    constexpr double kDtau = 0.1;
    Run r;
    std::vector<Sweep> branches = model.initial_branches(r.end.phi);
    for (int n = 0; n < 3000; ++n) {
      r.end = rk2_step(model, r.end, n * kDtau, kDtau, branches, delta);
      branches = model.updated_branches(branches, r.end.phi);
      r.max_phi_deg = std::max(r.max_phi_deg, r.end.phi / kRad);
    }
    return r;
  };
  const Run with_memory = run(true);
  EXPECT_GT(with_memory.max_phi_deg, 25.0);  // beyond the loop's high end (20), near the trim (30)
  EXPECT_NEAR(with_memory.end.phi / kRad, 10.0, 1e-3);
  EXPECT_NEAR(with_memory.end.rate, 0.0, 1e-6);
  const Run memoryless = run(false);
  EXPECT_GT(memoryless.max_phi_deg, 25.0);
  EXPECT_NEAR(memoryless.end.phi / kRad, 0.0, 1e-3);
  EXPECT_NEAR(memoryless.end.rate, 0.0, 1e-6);
}

TEST(Level2Hysteresis, RelaysSwitchAtTheLoopEndsAndKeepTheirStateInside) {
  const Level2Model model(hysteresis_table(), true, TableBranchKind::kOutward, 1e-4, kK);
  ASSERT_EQ(model.loops().size(), 2u);
  using enum Sweep;
  // From phi = 0: the starboard loop (below 0) on down, the port loop (above 0) on up.
  EXPECT_EQ(model.initial_branches(0.0), (std::vector<Sweep>{kDown, kUp}));
  EXPECT_EQ(model.initial_branches(10.0 * kRad), (std::vector<Sweep>{kDown, kUp}));
  EXPECT_EQ(model.initial_branches(-10.0 * kRad), (std::vector<Sweep>{kDown, kUp}));
  EXPECT_EQ(model.initial_branches(20.0 * kRad), (std::vector<Sweep>{kDown, kDown}));
  EXPECT_EQ(model.initial_branches(-20.0 * kRad), (std::vector<Sweep>{kUp, kUp}));

  std::vector<Sweep> r = model.initial_branches(0.0);
  r = model.updated_branches(r, 19.9 * kRad);
  EXPECT_EQ(r[1], kUp);  // inside: keeps its state
  EXPECT_NEAR(model.cl(10.0 * kRad, 0.0, 0.0, r), intact(10.0), 1e-15);
  r = model.updated_branches(r, 20.0 * kRad);
  EXPECT_EQ(r[1], kDown);  // at the high end
  r = model.updated_branches(r, 4.1 * kRad);
  EXPECT_EQ(r[1], kDown);
  EXPECT_NEAR(model.cl(10.0 * kRad, 0.0, 0.0, r), 0.0, 1e-15);  // burst: the +10 equilibrium
  r = model.updated_branches(r, 4.0 * kRad);
  EXPECT_EQ(r[1], kUp);  // at the low end
  EXPECT_EQ(r[0], kDown);
  r = model.updated_branches(r, -20.0 * kRad);
  EXPECT_EQ(r[0], kUp);
  r = model.updated_branches(r, -4.1 * kRad);
  EXPECT_EQ(r[0], kUp);
  r = model.updated_branches(r, -4.0 * kRad);
  EXPECT_EQ(r[0], kDown);
  EXPECT_THROW(model.cl(0.0, 0.0, 0.0, {}), std::invalid_argument);

  // A loop containing 0 starts on up unless the start forces it; one reaching the end is open.
  AeroTable t;
  t.phi_deg = {-20.0, -10.0, 0.0, 10.0, 20.0};
  t.up = {{0.0, 1.0, 1.0, 1.0, 0.0}, std::vector<double>(5, 0.0)};
  t.down = {{0.0, -1.0, -1.0, -1.0, 0.0}, std::vector<double>(5, 0.0)};
  const Level2Model merged(t, true, TableBranchKind::kOutward, 1e-4, kK);
  ASSERT_EQ(merged.loops().size(), 1u);
  EXPECT_EQ(merged.initial_branches(0.0), std::vector<Sweep>{kUp});
  EXPECT_EQ(merged.initial_branches(15.0 * kRad), std::vector<Sweep>{kUp});
  EXPECT_EQ(merged.initial_branches(20.0 * kRad), std::vector<Sweep>{kDown});
  t.down.cl.back() = -1.0;
  const std::vector<HysteresisLoop> open = hysteresis_loops(t, 1e-4);
  ASSERT_EQ(open.size(), 1u);
  EXPECT_EQ(open[0].phi_low_deg, -20.0);
  EXPECT_EQ(open[0].phi_high_deg, INFINITY);

  const Level2Model memoryless(hysteresis_table(), false, TableBranchKind::kOutward, 1e-4, kK);
  EXPECT_TRUE(memoryless.loops().empty());
  EXPECT_TRUE(memoryless.initial_branches(10.0 * kRad).empty());
  EXPECT_NEAR(memoryless.cl(10.0 * kRad, 0.0, 0.0, {}), intact(10.0), 1e-15);    // up
  EXPECT_NEAR(memoryless.cl(-10.0 * kRad, 0.0, 0.0, {}), -intact(10.0), 1e-15);  // down
}

}  // namespace
}  // namespace rollsim::dynamics
