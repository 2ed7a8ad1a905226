// SPDX-License-Identifier: MIT
// Evaluation of the elevon schedule's segments (testcase.md 4).
#include "dynamics/schedule.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace rollsim::dynamics {
namespace {

constexpr double kPi = std::numbers::pi;

double end_value(const ScheduleSegment& s) {
  return s.kind == SegmentKind::kRamp ? s.delta_end_deg : s.delta_start_deg;
}

double segment_value(const ScheduleSegment& seg, double tau) {
  if (seg.kind == SegmentKind::kHold) return seg.delta_start_deg;
  const double s = (tau - seg.tau_start) / (seg.tau_end - seg.tau_start);
  if (seg.kind == SegmentKind::kRamp) {
    return seg.delta_start_deg +
           (seg.delta_end_deg - seg.delta_start_deg) * (1.0 - std::cos(kPi * s)) / 2.0;
  }
  return seg.delta_start_deg - seg.amplitude_deg * (1.0 - std::cos(2.0 * kPi * s)) / 2.0;
}

double segment_rate(const ScheduleSegment& seg, double tau) {
  if (seg.kind == SegmentKind::kHold) return 0.0;
  const double length = seg.tau_end - seg.tau_start;
  const double s = (tau - seg.tau_start) / length;
  if (seg.kind == SegmentKind::kRamp) {
    return (seg.delta_end_deg - seg.delta_start_deg) * kPi * std::sin(kPi * s) / (2.0 * length);
  }
  return -seg.amplitude_deg * kPi * std::sin(2.0 * kPi * s) / length;
}

ScheduleSegment hold(double t0, double t1, double delta) {
  return {SegmentKind::kHold, t0, t1, delta, delta, 0.0};
}

ScheduleSegment ramp(double t0, double t1, double d0, double d1) {
  return {SegmentKind::kRamp, t0, t1, d0, d1, 0.0};
}

const char* kind_name(SegmentKind kind) {
  switch (kind) {
    case SegmentKind::kHold:
      return "hold";
    case SegmentKind::kRamp:
      return "ramp";
    case SegmentKind::kBump:
      return "bump";
  }
  return "?";
}

}  // namespace

std::vector<ScheduleSegment> paper_schedule(double bump_amplitude_deg) {
  return {hold(0.0, 26.9, 0.0),
          ramp(26.9, 52.4, 0.0, 5.0),
          hold(52.4, 157.0, 5.0),
          ramp(157.0, 183.0, 5.0, 0.0),
          hold(183.0, 288.0, 0.0),
          {SegmentKind::kBump, 288.0, 340.0, 0.0, 0.0, bump_amplitude_deg},
          hold(340.0, std::numeric_limits<double>::infinity(), 0.0)};
}

Schedule::Schedule(const ScheduleSettings& settings) : preset_(settings.preset) {
  if (preset_ == "paper") {
    segments_ = paper_schedule(settings.bump_amplitude);
  } else if (preset_ == "none") {
    segments_ = {hold(0.0, std::numeric_limits<double>::infinity(), 0.0)};
  } else if (preset_ == "custom") {
    if (settings.segments.empty()) {
      throw std::invalid_argument(
          "schedule.segments: a custom schedule needs at least one segment");
    }
    segments_ = settings.segments;
  } else {
    throw std::invalid_argument("schedule.preset: '" + preset_ +
                                "' is not one of paper, none, custom");
  }
}

double Schedule::delta_deg(double tau) const {
  if (tau <= segments_.front().tau_start) return segments_.front().delta_start_deg;
  for (const ScheduleSegment& seg : segments_) {
    if (tau <= seg.tau_end) return segment_value(seg, tau);
  }
  return end_value(segments_.back());
}

double Schedule::rate_deg(double tau) const {
  if (tau <= segments_.front().tau_start) return 0.0;
  for (const ScheduleSegment& seg : segments_) {
    if (tau <= seg.tau_end) return segment_rate(seg, tau);
  }
  return 0.0;
}

std::string Schedule::describe() const {
  std::ostringstream out;
  out << preset_ << ":";
  for (std::size_t n = 0; n < segments_.size(); ++n) {
    const ScheduleSegment& s = segments_[n];
    out << (n == 0 ? " " : ", ") << kind_name(s.kind) << " ";
    if (s.kind == SegmentKind::kRamp) {
      out << s.delta_start_deg << " -> " << s.delta_end_deg;
    } else if (s.kind == SegmentKind::kBump) {
      out << s.delta_start_deg - s.amplitude_deg;
    } else {
      out << s.delta_start_deg;
    }
    out << " [" << s.tau_start << ", " << s.tau_end << (std::isinf(s.tau_end) ? ")" : "]");
  }
  return out.str();
}

}  // namespace rollsim::dynamics
