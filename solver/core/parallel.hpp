// SPDX-License-Identifier: MIT
// When a loop is worth sharing among threads. Waking the team costs microseconds with spinning
// threads and tens of microseconds with sleeping ones (OMP_WAIT_POLICY=PASSIVE); a loop over a
// few hundred cells (the coarsest multigrid levels of the small grids) takes less than that, so
// it runs on the calling thread. No result depends on this: every loop of the solver gives the
// same bits on any number of threads.
#pragma once

#include <cstddef>

namespace rollsim {

inline constexpr std::size_t kMinParallelItems = 2048;

inline bool worth_threads(std::size_t items) { return items >= kMinParallelItems; }

}  // namespace rollsim
