// SPDX-License-Identifier: MIT
// The elevon schedule delta(tau) of testcase.md 4: a list of contiguous hold, ramp and bump
// segments (the "paper" preset is one such list), evaluated with its analytic rate so that the
// grid deformation can give the elevon surfaces their exact velocity.
#pragma once

#include <string>
#include <vector>

#include "case/case.hpp"

namespace rollsim::dynamics {

class Schedule {
 public:
  // Throws std::invalid_argument for an unknown preset or an empty custom list; the ranges and
  // contiguity of custom segments are validate()'s job (case/case.cpp).
  explicit Schedule(const ScheduleSettings& settings);

  // Asymmetric elevon deflection [deg]. Before the first segment it is the first segment's
  // start value (the steady solution the run starts from); after the last one it is held at
  // the last segment's end value.
  double delta_deg(double tau) const;
  // d delta / d tau [deg per unit tau], analytic.
  double rate_deg(double tau) const;

  // The paper preset's last segment is a hold that ends at +infinity.
  const std::vector<ScheduleSegment>& segments() const { return segments_; }

  // One line for logs: "paper: hold 0 [0, 26.9], ramp 0 -> 5 [26.9, 52.4], ...".
  std::string describe() const;

 private:
  std::string preset_;
  std::vector<ScheduleSegment> segments_;
};

// The table of testcase.md 4 with the bump's amplitude A [deg] (peak -A at tau = 314).
std::vector<ScheduleSegment> paper_schedule(double bump_amplitude_deg);

}  // namespace rollsim::dynamics
