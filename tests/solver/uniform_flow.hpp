// SPDX-License-Identifier: MIT
// The largest deviation of a level's cells from a uniform state, for free-stream preservation.
#pragma once

#include <algorithm>

#include "flow/flow_level.hpp"

namespace rollsim::flow {

inline double max_deviation(const FlowLevel& L, const Cons& u) {
  double d = 0.0;
  for (int k = 0; k < L.block.ck(); ++k) {
    for (int j = 0; j < L.block.cj(); ++j) {
      for (int i = 0; i < L.block.ci(); ++i) {
        d = std::max(d, (L.U(i, j, k).q - u.q).cwiseAbs().maxCoeff());
      }
    }
  }
  return d;
}

}  // namespace rollsim::flow
