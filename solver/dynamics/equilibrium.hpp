// SPDX-License-Identifier: MIT
// The equilibrium outcomes of a run (service.md "Equilibrium outcomes"): every hold segment of
// the elevon schedule that the history reaches, and the end of the run, classified from the roll
// history alone. Each outcome carries its window, its figures and the rule that decided it, in
// words and numbers, so that a user can see why.
//
// Windows. A hold is classified over the last `hold_window_fraction` of the part of it that the
// history covers: the start of a hold is still the transient of the ramp or bump before it, and
// the question is where the motion goes. The end of the run is classified over its last
// `end_window` of tau (or the whole history if shorter). An empty history has no outcomes.
//
// Rules, tried in this order; the first that applies decides:
//   departed      |phi| exceeds `departure_angle` somewhere in the window: the wing has left the
//                 range of the case (the sting, the grid and the tables end there), which a few
//                 records suffice to show; the rule says "autorotation" when |phi| keeps growing
//                 from there to the end of the window.
//   undetermined  fewer than `min_samples` records in the window: nothing more can be told.
//   settled       max |dphi/dtau| <= `rate_tolerance` and the peak-to-peak of phi <=
//                 `amplitude_tolerance`: at rest; phi_eq is the window's mean phi.
//   converging /  a least-squares fit of phi_eq + A exp(-sigma t) cos(omega t + psi), t = tau -
//   diverging     tau_start, is acceptable (R^2 >= `min_r_squared` and the standard error of
//                 phi_eq <= `max_phi_eq_stderr`) and sigma is resolved (|sigma| > 2 standard
//                 errors): sigma > 0 converges to phi_eq (taken from the fit, so a run need not
//                 wait for the oscillation to die out), sigma < 0 diverges.
//   diverging     without an acceptable fit, when at least 4 successive half-cycle peaks of
//                 |phi - mean| each exceed the one before: growth even if the shape is not the
//                 model's (a nonlinear oscillation).
//   undetermined  otherwise; the rule says what failed (the fit's R^2, its standard errors).
// The fit is Levenberg-Marquardt from a deterministic start: omega from the zero crossings of
// phi - mean, sigma from the decay of the half-cycle peaks, and the linear parameters by linear
// least squares for those; no randomness, so classifying twice gives identical outcomes. A
// window with fewer than two zero crossings of phi - mean has no oscillation to determine omega
// and psi: it is fitted with the model's aperiodic limit omega = 0, phi_eq + A exp(-sigma t).
//
// Branch (testcase.md 7), only for outcomes with a phi_eq (settled, converging): otherwise
// unknown. Trimmed when max |delta| over the window's records > `trim_tolerance` (the elevons make
// the equilibrium). With neutral elevons, the roll angle and the breakdown positions each name a
// side or none, and
//   symmetric  neither names a side: |phi_eq| < `symmetric_tolerance` and the breakdown is
//              symmetric (both sides intact, or both burst within `breakdown_tolerance` x/c_r);
//   port-burst / starboard-burst  the side that they name; unknown if they name opposite sides;
//   both-burst  |phi_eq| < `symmetric_tolerance` with both cores burst over the wing, more than
//              `breakdown_tolerance` apart: neither the symmetric state nor the one-sided burst
//              equilibria, but a state between them (the Roe-MUSCL wing on `paper` settles at
//              +2.7 deg so, docs/validation.md); the sign of phi_eq tells which side is up.
// Sign convention (testcase.md 1 and 2): phi is right-handed about +x with y to starboard and z
// up, so phi > 0 lifts the starboard wing and lowers the port wing. The free stream then has a
// body-axis component u sin(alpha) sin(phi) along +y: it blows from port to starboard, the port
// leading edge is windward and its vortex, the stronger one, bursts first. So phi_eq > 0 goes
// with port breakdown upstream of starboard (smaller x/c_r), which testcase.md 7 confirms: +10
// deg is the port-burst equilibrium. Port is y < 0 (flow/forces.hpp), the side of the port tip in
// flow/breakdown.cpp.
// The breakdown positions (the window means of Outcome) name the side that bursts alone, or the
// one bursting more than `breakdown_tolerance` upstream of the other. A window without breakdown
// over the wing on either side (also a history without the flow field, e.g. level-2) is judged
// from phi alone, and the rule says so.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "case/case.hpp"
#include "flow/simulation_state.hpp"

namespace rollsim::dynamics {

struct EquilibriumSettings {
  double hold_window_fraction = 0.5;  // share of the covered hold, at its end, in (0, 1]
  double end_window = 60.0;           // tau at the end of the run (the paper's last hold), > 0
  int min_samples = 20;               // records a window needs, >= 6 (the fit has 5 parameters)
  double rate_tolerance = 1e-3;       // settled: max |dphi/dtau| [rad per unit tau]
  double amplitude_tolerance = 0.5;   // settled: peak-to-peak of phi [deg]
  double min_r_squared = 0.95;        // an acceptable fit explains this share of the variance
  double max_phi_eq_stderr = 0.5;     // ... and gives phi_eq to this standard error [deg]
  double departure_angle = 90.0;      // |phi| beyond this has departed [deg]
  double trim_tolerance = 0.1;        // |delta| beyond this is trimmed [deg]
  double symmetric_tolerance = 5.0;   // |phi_eq| below this is symmetric [deg]
  double breakdown_tolerance = 0.05;  // port and starboard breakdown this close are symmetric [c_r]
  double breakdown_presence = 0.5;    // a side has a breakdown position if over the wing in more
                                      // than this share of the window's records, in [0, 1)
  int max_iterations = 200;           // Levenberg-Marquardt iterations at most, >= 1

  // Throws std::invalid_argument whose message starts with the offending field's name.
  void validate() const;

  bool operator==(const EquilibriumSettings&) const = default;
};

enum class OutcomeKind { kHold, kEnd };
enum class Classification { kSettled, kConverging, kDiverging, kDeparted, kUndetermined };
enum class Branch { kSymmetric, kPortBurst, kStarboardBurst, kBothBurst, kTrimmed, kUnknown };

// "hold", "end"; "settled", "converging", "diverging", "departed", "undetermined"; "symmetric",
// "port-burst", "starboard-burst", "both-burst", "trimmed", "unknown".
std::string to_string(OutcomeKind kind);
std::string to_string(Classification classification);
std::string to_string(Branch branch);

// phi_eq + A exp(-sigma t) cos(omega t + psi), t = tau - tau_start of the window, fitted to phi.
struct DampedFit {
  double phi_eq_deg = 0.0;
  double amplitude_deg = 0.0;   // A >= 0, at the window's start
  double frequency = 0.0;       // omega >= 0 [rad per unit tau]
  double damping = 0.0;         // sigma [1 / unit tau]; > 0 decays
  double phase = 0.0;           // psi [rad]
  double r_squared = 0.0;       // 1 - residual / variance of phi about its mean
  double phi_eq_stderr = 0.0;   // standard errors [deg], [1 / unit tau], from the residual and
  double damping_stderr = 0.0;  // the Jacobian at the optimum
  double rms_residual_deg = 0.0;
  int iterations = 0;

  bool operator==(const DampedFit&) const = default;
};

struct Outcome {
  OutcomeKind kind = OutcomeKind::kEnd;
  int segment = -1;        // index into the schedule's segments; -1 for the end of the run
  double tau_start = 0.0;  // the window
  double tau_end = 0.0;
  int samples = 0;         // history records in the window
  double delta_deg = 0.0;  // a hold's held value; the end: the mean over the window
  Classification classification = Classification::kUndetermined;
  std::optional<double> phi_eq_deg;  // settled and converging only
  double amplitude_deg = 0.0;        // half the peak-to-peak of phi over the window
  double max_rate = 0.0;             // max |dphi/dtau| over the window [rad per unit tau]
  std::optional<DampedFit> fit;      // whenever the fit was tried (also a refused one)
  Branch branch = Branch::kUnknown;
  // Mean x / c_r over the records with breakdown on that side; none unless breakdown is over the
  // wing in more than breakdown_presence of the window's records.
  std::optional<double> breakdown_port_x;
  std::optional<double> breakdown_starboard_x;
  std::string rule;  // the classification's rule and numbers, then the branch's

  bool operator==(const Outcome&) const = default;
};

// The records of a history in increasing tau whose tau is in the window [t0, t1], with a rounding
// margin so that a record on the boundary of a hold (tau = step * dtau) counts.
std::span<const flow::StepRecord> records_in(const std::vector<flow::StepRecord>& history,
                                             double t0,
                                             double t1);

// One outcome per hold segment the history reaches (in schedule order), then the end of the run.
// The history must be in increasing tau (std::invalid_argument otherwise); settings are
// validate()d.
std::vector<Outcome> classify_equilibria(const std::vector<flow::StepRecord>& history,
                                         const std::vector<ScheduleSegment>& segments,
                                         const EquilibriumSettings& settings = {});

}  // namespace rollsim::dynamics
