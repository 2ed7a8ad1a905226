// SPDX-License-Identifier: MIT
// The equilibrium classifier: windows, the rules of equilibrium.hpp, and the damped-oscillation
// fit (Levenberg-Marquardt on phi_eq, a, b, sigma, omega with A cos(omega t + psi) written as
// a cos(omega t) + b sin(omega t), which is linear in a and b and has no phase wrap).
#include "dynamics/equilibrium.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>

namespace rollsim::dynamics {
namespace {

using flow::StepRecord;
using Params = Eigen::Matrix<double, 5, 1>;  // phi_eq, a, b, sigma, omega

constexpr double kPi = std::numbers::pi;
constexpr int kParameters = 5;
constexpr int kMinGrowingPeaks = 4;      // fewer increasing peaks happen by chance in noise
constexpr double kResolvedSigmas = 2.0;  // |sigma| beyond this many standard errors is resolved

[[noreturn]] void fail(const std::string& field, const std::string& problem) {
  throw std::invalid_argument(field + ": " + problem);
}

std::string show(double value) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof text, value);
  return std::string(text, result.ptr);
}

void check_at_least(const char* field, double value, double lo) {
  if (!(value >= lo) || std::isinf(value))
    fail(field, show(value) + " is not in [" + show(lo) + ", inf)");
}

void check_above(const char* field, double value, double lo) {
  if (!(value > lo) || std::isinf(value))
    fail(field, show(value) + " is not in (" + show(lo) + ", inf)");
}

// Figures in rules: three significant digits.
std::string num(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

// Taus in rules: as the schedule writes them (104.7, 157).
std::string at(double tau) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", tau);
  return text;
}

// Zero crossings of d (linear interpolation) and the largest |d| of each complete half cycle
// between two crossings, with its time.
struct Crossings {
  std::vector<double> times;
  std::vector<double> peak_times;
  std::vector<double> peaks;
};

Crossings crossings(const std::vector<double>& t, const std::vector<double>& d) {
  Crossings c;
  double peak = 0.0;
  double peak_time = 0.0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (i > 0 && (d[i] >= 0.0) != (d[i - 1] >= 0.0)) {
      if (!c.times.empty()) {
        c.peaks.push_back(peak);
        c.peak_times.push_back(peak_time);
      }
      c.times.push_back(t[i - 1] + (t[i] - t[i - 1]) * d[i - 1] / (d[i - 1] - d[i]));
      peak = 0.0;
    }
    if (std::abs(d[i]) > peak) {
      peak = std::abs(d[i]);
      peak_time = t[i];
    }
  }
  return c;
}

// Residuals (model - phi) and, if J is given, their Jacobian in the free parameters.
double evaluate(const Params& p,
                const std::vector<int>& free,
                const std::vector<double>& t,
                const std::vector<double>& phi,
                Eigen::VectorXd& r,
                Eigen::MatrixXd* J) {
  const int n = static_cast<int>(t.size());
  for (int i = 0; i < n; ++i) {
    const double e = std::exp(-p[3] * t[i]);
    const double c = std::cos(p[4] * t[i]);
    const double s = std::sin(p[4] * t[i]);
    const double osc = p[1] * c + p[2] * s;
    r[i] = p[0] + e * osc - phi[i];
    if (J != nullptr) {
      const double all[kParameters] = {
          1.0, e * c, e * s, -t[i] * e * osc, t[i] * e * (p[2] * c - p[1] * s)};
      for (int k = 0; k < static_cast<int>(free.size()); ++k) (*J)(i, k) = all[free[k]];
    }
  }
  return r.squaredNorm();
}

// The start. Oscillating: omega from the zero crossings of phi - mean (a half period between
// successive ones) and sigma from the decay of the half-cycle peaks (0 without two). Otherwise
// omega = 0 and a decay over the window, which LM may turn into growth. Then phi_eq, a, b by
// linear least squares for that omega and sigma.
Params start(const std::vector<double>& t,
             const std::vector<double>& phi,
             const Crossings& c,
             bool oscillating) {
  double omega = 0.0;
  double sigma = 1.0 / (t.back() - t.front());
  if (oscillating) {
    omega = kPi * static_cast<double>(c.times.size() - 1) / (c.times.back() - c.times.front());
    sigma = 0.0;
    if (c.peaks.size() >= 2 && c.peaks.front() > 0.0 && c.peaks.back() > 0.0) {
      sigma = -std::log(c.peaks.back() / c.peaks.front()) /
              (c.peak_times.back() - c.peak_times.front());
    }
  }
  const int n = static_cast<int>(t.size());
  const int columns = oscillating ? 3 : 2;
  Eigen::MatrixXd A(n, columns);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) {
    const double e = std::exp(-sigma * t[i]);
    A(i, 0) = 1.0;
    A(i, 1) = e * std::cos(omega * t[i]);
    if (oscillating) A(i, 2) = e * std::sin(omega * t[i]);
    y[i] = phi[i];
  }
  const Eigen::VectorXd lin = A.colPivHouseholderQr().solve(y);
  Params p;
  p << lin[0], lin[1], oscillating ? lin[2] : 0.0, sigma, omega;
  return p;
}

// Levenberg-Marquardt with Marquardt's diagonal scaling; t is tau - tau_start. A window with
// fewer than two zero crossings of phi - mean shows no oscillation: omega and b are held at 0
// (the model's aperiodic limit phi_eq + A exp(-sigma t)), as they are not determined by it.
DampedFit fit_damped(const std::vector<double>& t,
                     const std::vector<double>& phi,
                     double mean,
                     const Crossings& c,
                     int max_iterations) {
  const int n = static_cast<int>(t.size());
  const bool oscillating = c.times.size() >= 2;
  const std::vector<int> free =
      oscillating ? std::vector<int>{0, 1, 2, 3, 4} : std::vector<int>{0, 1, 3};
  const int m = static_cast<int>(free.size());
  Params p = start(t, phi, c, oscillating);
  Eigen::VectorXd r(n);
  Eigen::VectorXd r_try(n);
  Eigen::MatrixXd J(n, m);
  double cost = evaluate(p, free, t, phi, r, &J);
  double lambda = 1e-3;
  int iteration = 0;
  while (iteration < max_iterations) {
    ++iteration;
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    // A zero column (a = b = 0 leaves sigma and omega free) still gets a little damping.
    const double floor = 1e-12 * JtJ.diagonal().maxCoeff();
    bool accepted = false;
    double drop = 0.0;
    while (lambda < 1e12) {
      Eigen::MatrixXd M = JtJ;
      for (int k = 0; k < m; ++k) M(k, k) += lambda * std::max(JtJ(k, k), floor);
      const Eigen::VectorXd step = M.ldlt().solve(g);
      Params trial = p;
      for (int k = 0; k < m; ++k) trial[free[k]] -= step[k];
      const double cost_try = evaluate(trial, free, t, phi, r_try, nullptr);
      if (std::isfinite(cost_try) && cost_try < cost) {
        drop = cost - cost_try;
        p = trial;
        cost = evaluate(p, free, t, phi, r, &J);
        lambda = std::max(lambda / 10.0, 1e-12);
        accepted = true;
        break;
      }
      lambda *= 10.0;
    }
    if (!accepted || drop <= 1e-15 * cost) break;
  }
  if (p[4] < 0.0) {  // cos(-w t) = cos(w t), sin(-w t) = -sin(w t)
    p[4] = -p[4];
    p[2] = -p[2];
  }
  evaluate(p, free, t, phi, r, &J);

  double sst = 0.0;
  for (double v : phi) sst += (v - mean) * (v - mean);
  DampedFit f;
  f.phi_eq_deg = p[0];
  f.amplitude_deg = std::hypot(p[1], p[2]);
  f.frequency = p[4];
  f.damping = p[3];
  f.phase = std::atan2(-p[2], p[1]);  // A cos(psi) = a, -A sin(psi) = b
  f.r_squared = sst > 0.0 ? 1.0 - cost / sst : (cost == 0.0 ? 1.0 : 0.0);
  f.rms_residual_deg = std::sqrt(cost / n);
  f.iterations = iteration;
  // Covariance s^2 (J^T J)^-1; a singular J^T J leaves parameters unresolved: infinite errors.
  // phi_eq and sigma are free parameters 0 and 3 (phi_eq, a, b, sigma, omega), or 0 and 2
  // (phi_eq, a, sigma).
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(J.transpose() * J);
  if (lu.isInvertible()) {
    const Eigen::MatrixXd cov = cost / (n - m) * lu.inverse();
    const int k_sigma = oscillating ? 3 : 2;
    f.phi_eq_stderr = std::sqrt(std::max(cov(0, 0), 0.0));
    f.damping_stderr = std::sqrt(std::max(cov(k_sigma, k_sigma), 0.0));
  } else {
    f.phi_eq_stderr = std::numeric_limits<double>::infinity();
    f.damping_stderr = std::numeric_limits<double>::infinity();
  }
  return f;
}

std::string fit_figures(const DampedFit& f) {
  return "R^2 " + num(f.r_squared) + ", se(phi_eq) " + num(f.phi_eq_stderr) + " deg, sigma " +
         num(f.damping) + " +- " + num(f.damping_stderr) + ", omega " +
         (f.frequency == 0.0 ? "0 (aperiodic: under two zero crossings)" : num(f.frequency)) +
         ", A " + num(f.amplitude_deg) + " deg";
}

// The classification of the records `w` of the window [t0, t1] (no branch yet).
void classify_motion(
    std::span<const StepRecord> w, double t0, double t1, const EquilibriumSettings& s, Outcome& o) {
  const std::string over = " over tau " + at(t0) + ".." + at(t1);
  const int n = static_cast<int>(w.size());
  const std::string too_few = "undetermined: too few samples: " + std::to_string(n) + " < " +
                              std::to_string(s.min_samples) + over;
  if (n == 0) {
    o.rule = too_few;
    return;
  }
  double lo = w.front().phi_deg;
  double hi = lo;
  double sum = 0.0;
  for (const StepRecord& r : w) {
    lo = std::min(lo, r.phi_deg);
    hi = std::max(hi, r.phi_deg);
    sum += r.phi_deg;
    o.max_rate = std::max(o.max_rate, std::abs(r.dphi_dtau));
  }
  const double mean = sum / n;
  o.amplitude_deg = (hi - lo) / 2.0;

  const auto out = std::find_if(w.begin(), w.end(), [&](const StepRecord& r) {
    return std::abs(r.phi_deg) > s.departure_angle;
  });
  if (out != w.end()) {
    o.classification = Classification::kDeparted;
    const bool growing =
        std::adjacent_find(out, w.end(), [](const StepRecord& a, const StepRecord& b) {
          return std::abs(b.phi_deg) < std::abs(a.phi_deg);
        }) == w.end();
    const double peak = std::max(std::abs(lo), std::abs(hi));
    o.rule = growing ? "departed: autorotation: |phi| passes " + num(s.departure_angle) +
                           " deg at tau " + at(out->tau) + " and keeps growing to " +
                           num(std::abs(w.back().phi_deg)) + " deg at tau " + at(w.back().tau)
                     : "departed: |phi| reaches " + num(peak) + " deg > " + num(s.departure_angle) +
                           " deg (first at tau " + at(out->tau) + ")";
    o.rule += over;
    return;
  }
  if (n < s.min_samples) {
    o.rule = too_few;
    return;
  }
  const double p2p = hi - lo;
  if (o.max_rate <= s.rate_tolerance && p2p <= s.amplitude_tolerance) {
    o.classification = Classification::kSettled;
    o.phi_eq_deg = mean;
    o.rule = "settled: max |dphi/dtau| " + num(o.max_rate) + " <= " + num(s.rate_tolerance) +
             " and peak-to-peak " + num(p2p) + " deg <= " + num(s.amplitude_tolerance) + " deg" +
             over + "; phi_eq = mean phi = " + num(mean) + " deg";
    return;
  }
  const std::string unsettled =
      "max |dphi/dtau| " + num(o.max_rate) + ", peak-to-peak " + num(p2p) + " deg; ";

  std::vector<double> t(n);
  std::vector<double> phi(n);
  std::vector<double> d(n);
  for (int i = 0; i < n; ++i) {
    t[i] = w[i].tau - t0;
    phi[i] = w[i].phi_deg;
    d[i] = phi[i] - mean;
  }
  const Crossings c = crossings(t, d);
  const DampedFit f = fit_damped(t, phi, mean, c, s.max_iterations);
  o.fit = f;
  const bool good = f.r_squared >= s.min_r_squared && f.phi_eq_stderr <= s.max_phi_eq_stderr;
  const bool resolved = std::abs(f.damping) > kResolvedSigmas * f.damping_stderr;
  const std::string model = "fit of phi_eq + A exp(-sigma t) cos(omega t + psi)" + over + " (" +
                            std::to_string(n) + " samples): " + fit_figures(f);
  if (good && resolved && f.damping > 0.0) {
    o.classification = Classification::kConverging;
    o.phi_eq_deg = f.phi_eq_deg;
    o.rule = "converging: " + unsettled + model + "; R^2 >= " + num(s.min_r_squared) +
             ", se(phi_eq) <= " + num(s.max_phi_eq_stderr) + " deg, sigma > 0 resolved; phi_eq " +
             num(f.phi_eq_deg) + " deg";
    return;
  }
  if (good && resolved) {
    o.classification = Classification::kDiverging;
    o.rule = "diverging: " + unsettled + model + "; R^2 >= " + num(s.min_r_squared) +
             ", sigma < 0 resolved";
    return;
  }
  const bool peaks_grow =
      static_cast<int>(c.peaks.size()) >= kMinGrowingPeaks &&
      std::adjacent_find(c.peaks.begin(), c.peaks.end(), std::greater_equal<>()) == c.peaks.end();
  if (peaks_grow) {
    o.classification = Classification::kDiverging;
    o.rule = "diverging: " + std::to_string(c.peaks.size()) +
             " successive half-cycle peaks of |phi - mean| grow, " + num(c.peaks.front()) + " to " +
             num(c.peaks.back()) + " deg" + over + "; the " + model + " is not used";
    return;
  }
  std::string why;
  if (f.r_squared < s.min_r_squared) {
    why = "poor fit: R^2 " + num(f.r_squared) + " < " + num(s.min_r_squared);
  } else if (f.phi_eq_stderr > s.max_phi_eq_stderr) {
    why = "phi_eq not determined: se(phi_eq) " + num(f.phi_eq_stderr) + " deg > " +
          num(s.max_phi_eq_stderr) + " deg";
  } else {
    why = "damping not resolved: |sigma| " + num(std::abs(f.damping)) +
          " <= " + num(kResolvedSigmas) + " x se " + num(f.damping_stderr);
  }
  o.rule = "undetermined: " + unsettled + why + "; " + model;
}

std::optional<double> mean_breakdown(std::span<const StepRecord> w,
                                     std::optional<double> StepRecord::*side,
                                     double presence) {
  double sum = 0.0;
  int count = 0;
  for (const StepRecord& r : w) {
    if (const std::optional<double>& x = r.*side) {
      sum += *x;
      ++count;
    }
  }
  if (count == 0 || count <= presence * static_cast<double>(w.size())) return std::nullopt;
  return sum / count;
}

// The branch of equilibrium.hpp, appended to the rule.
void judge_branch(std::span<const StepRecord> w, const EquilibriumSettings& s, Outcome& o) {
  if (!o.phi_eq_deg) {
    o.branch = Branch::kUnknown;
    o.rule += "; branch unknown: no equilibrium angle";
    return;
  }
  double max_delta = 0.0;
  for (const StepRecord& r : w) max_delta = std::max(max_delta, std::abs(r.delta_deg));
  if (max_delta > s.trim_tolerance) {
    o.branch = Branch::kTrimmed;
    o.rule += "; branch trimmed: max |delta| " + num(max_delta) + " deg > " +
              num(s.trim_tolerance) + " deg";
    return;
  }
  // Sides: +1 port, -1 starboard, 0 none.
  const double phi_eq = *o.phi_eq_deg;
  const int by_phi = phi_eq >= s.symmetric_tolerance    ? 1
                     : phi_eq <= -s.symmetric_tolerance ? -1
                                                        : 0;
  std::string phi_text = by_phi != 0 ? "phi_eq " + num(phi_eq) + " deg, |phi_eq| >= "
                                     : "|phi_eq| " + num(std::abs(phi_eq)) + " deg < ";
  phi_text += num(s.symmetric_tolerance) + " deg";
  const std::optional<double> port = o.breakdown_port_x;
  const std::optional<double> starboard = o.breakdown_starboard_x;
  int by_breakdown = 0;
  bool both_burst_apart = false;
  std::string breakdown_text;
  if (!port && !starboard) {
    breakdown_text = "no breakdown over the wing in the window: judged from phi alone";
  } else if (port && starboard) {
    const double diff = *port - *starboard;
    if (std::abs(diff) <= s.breakdown_tolerance) {
      breakdown_text = "breakdown symmetric: port " + num(*port) + ", starboard " +
                       num(*starboard) + " x/c_r within " + num(s.breakdown_tolerance);
    } else {
      by_breakdown = diff < 0.0 ? 1 : -1;
      both_burst_apart = true;
      breakdown_text = std::string(diff < 0.0 ? "port" : "starboard") +
                       " breaks down upstream: port " + num(*port) + ", starboard " +
                       num(*starboard) + " x/c_r";
    }
  } else {
    by_breakdown = port ? 1 : -1;
    breakdown_text = port ? "port breaks down at " + num(*port) + " x/c_r, starboard intact"
                          : "starboard breaks down at " + num(*starboard) + " x/c_r, port intact";
  }
  const std::string why = phi_text + "; " + breakdown_text;
  if (by_phi != 0 && by_breakdown != 0 && by_phi != by_breakdown) {
    o.branch = Branch::kUnknown;
    o.rule += "; branch unknown: roll angle and breakdown name opposite sides: " + why;
    return;
  }
  if (by_phi == 0 && both_burst_apart) {
    o.branch = Branch::kBothBurst;
    o.rule += "; branch both-burst: " + why;
    return;
  }
  const int side = by_phi != 0 ? by_phi : by_breakdown;
  o.branch = side > 0   ? Branch::kPortBurst
             : side < 0 ? Branch::kStarboardBurst
                        : Branch::kSymmetric;
  o.rule += "; branch " + to_string(o.branch) + ": " + why;
}

Outcome classify_window(const std::vector<StepRecord>& history,
                        OutcomeKind kind,
                        int segment,
                        double t0,
                        double t1,
                        const EquilibriumSettings& s) {
  Outcome o;
  o.kind = kind;
  o.segment = segment;
  o.tau_start = t0;
  o.tau_end = t1;
  const std::span<const StepRecord> w = records_in(history, t0, t1);
  o.samples = static_cast<int>(w.size());
  double delta_sum = 0.0;
  for (const StepRecord& r : w) delta_sum += r.delta_deg;
  if (!w.empty()) o.delta_deg = delta_sum / static_cast<double>(w.size());
  o.breakdown_port_x = mean_breakdown(w, &StepRecord::breakdown_port_x, s.breakdown_presence);
  o.breakdown_starboard_x =
      mean_breakdown(w, &StepRecord::breakdown_starboard_x, s.breakdown_presence);
  classify_motion(w, t0, t1, s, o);
  judge_branch(w, s, o);
  return o;
}

}  // namespace

std::span<const StepRecord> records_in(const std::vector<StepRecord>& h, double t0, double t1) {
  const double eps = 1e-9 * std::max(1.0, std::abs(t1));
  const auto first = std::lower_bound(
      h.begin(), h.end(), t0 - eps, [](const StepRecord& r, double t) { return r.tau < t; });
  const auto last = std::upper_bound(
      first, h.end(), t1 + eps, [](double t, const StepRecord& r) { return t < r.tau; });
  return {first, last};
}

void EquilibriumSettings::validate() const {
  check_above("hold_window_fraction", hold_window_fraction, 0.0);
  if (hold_window_fraction > 1.0) {
    fail("hold_window_fraction", show(hold_window_fraction) + " is not in (0, 1]");
  }
  check_above("end_window", end_window, 0.0);
  if (min_samples < kParameters + 1) {
    fail("min_samples",
         std::to_string(min_samples) + " is below " + std::to_string(kParameters + 1));
  }
  check_at_least("rate_tolerance", rate_tolerance, 0.0);
  check_at_least("amplitude_tolerance", amplitude_tolerance, 0.0);
  check_at_least("min_r_squared", min_r_squared, 0.0);
  if (min_r_squared > 1.0) fail("min_r_squared", show(min_r_squared) + " is not in [0, 1]");
  check_at_least("max_phi_eq_stderr", max_phi_eq_stderr, 0.0);
  check_above("departure_angle", departure_angle, 0.0);
  check_at_least("trim_tolerance", trim_tolerance, 0.0);
  check_at_least("symmetric_tolerance", symmetric_tolerance, 0.0);
  check_at_least("breakdown_tolerance", breakdown_tolerance, 0.0);
  check_at_least("breakdown_presence", breakdown_presence, 0.0);
  if (breakdown_presence >= 1.0) {
    fail("breakdown_presence", show(breakdown_presence) + " is not in [0, 1)");
  }
  if (max_iterations < 1) fail("max_iterations", std::to_string(max_iterations) + " is below 1");
}

std::string to_string(OutcomeKind kind) { return kind == OutcomeKind::kHold ? "hold" : "end"; }

std::string to_string(Classification classification) {
  switch (classification) {
    case Classification::kSettled:
      return "settled";
    case Classification::kConverging:
      return "converging";
    case Classification::kDiverging:
      return "diverging";
    case Classification::kDeparted:
      return "departed";
    case Classification::kUndetermined:
      return "undetermined";
  }
  return "undetermined";
}

std::string to_string(Branch branch) {
  switch (branch) {
    case Branch::kSymmetric:
      return "symmetric";
    case Branch::kPortBurst:
      return "port-burst";
    case Branch::kStarboardBurst:
      return "starboard-burst";
    case Branch::kBothBurst:
      return "both-burst";
    case Branch::kTrimmed:
      return "trimmed";
    case Branch::kUnknown:
      return "unknown";
  }
  return "unknown";
}

std::vector<Outcome> classify_equilibria(const std::vector<StepRecord>& history,
                                         const std::vector<ScheduleSegment>& segments,
                                         const EquilibriumSettings& settings) {
  settings.validate();
  for (std::size_t i = 1; i < history.size(); ++i) {
    if (!(history[i].tau > history[i - 1].tau)) {
      throw std::invalid_argument("history: tau " + show(history[i].tau) + " of step " +
                                  std::to_string(history[i].step) + " does not follow " +
                                  show(history[i - 1].tau));
    }
  }
  std::vector<Outcome> outcomes;
  if (history.empty()) return outcomes;
  const double first = history.front().tau;
  const double last = history.back().tau;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const ScheduleSegment& seg = segments[i];
    if (seg.kind != SegmentKind::kHold) continue;
    const double t0 = std::max(seg.tau_start, first);
    const double t1 = std::min(seg.tau_end, last);
    if (!(t1 > t0)) continue;
    Outcome o = classify_window(history,
                                OutcomeKind::kHold,
                                static_cast<int>(i),
                                t1 - settings.hold_window_fraction * (t1 - t0),
                                t1,
                                settings);
    o.delta_deg = seg.delta_start_deg;
    outcomes.push_back(std::move(o));
  }
  outcomes.push_back(classify_window(
      history, OutcomeKind::kEnd, -1, std::max(first, last - settings.end_window), last, settings));
  return outcomes;
}

}  // namespace rollsim::dynamics
