// SPDX-License-Identifier: MIT
// The wall time a steady solve has left to its residual drop. A multigrid solver's residual
// falls fastest in its first cycles, so the mean rate since the start promises far too little
// time (a tenth of it for Roe-MUSCL on the wing); the rate over the recent cycles is used.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace rollsim::flow {

class ConvergencePace {
 public:
  // After every cycle: the wall time since the start and the residual drop so far, in orders.
  void add(double seconds, double drop_orders) { samples_.push_back({seconds, drop_orders}); }

  // Seconds until the drop reaches target_orders, at the rate of the last quarter of the
  // cycles, and at most the time cycles_left more cycles take at the mean pace (the only
  // estimate while the recent rate is not positive).
  double seconds_left(double target_orders, int cycles_left) const {
    if (samples_.empty()) return 0.0;
    const Sample& now = samples_.back();
    const std::size_t n = samples_.size();
    const double by_cycles = now.seconds / static_cast<double>(n) * std::max(cycles_left, 0);
    if (now.drop >= target_orders) return 0.0;
    if (n < 2) return by_cycles;
    const Sample& then = samples_[n - 1 - std::max<std::size_t>(1, n / 4)];
    const double rate = (now.drop - then.drop) / (now.seconds - then.seconds);
    if (!(rate > 0.0)) return by_cycles;
    return std::min(by_cycles, (target_orders - now.drop) / rate);
  }

 private:
  struct Sample {
    double seconds;
    double drop;
  };
  std::vector<Sample> samples_;
};

}  // namespace rollsim::flow
