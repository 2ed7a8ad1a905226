// SPDX-License-Identifier: MIT
// What a coupled run is at the end of physical step n: everything the dual-time integrator, the
// roll integrator and the grid motion read to take step n + 1, plus the history so far. A run
// rebuilt from this state (a checkpoint) continues bit for bit; the grid, its metrics and its
// swept volumes are recomputed exactly from the two poses.
#pragma once

#include <algorithm>
#include <optional>
#include <span>
#include <vector>

#include "core/array3.hpp"
#include "core/state.hpp"
#include "dynamics/roll.hpp"

namespace rollsim::flow {

// Where the grid is: the body deflected by delta and then rolled by phi about x.
struct GridPose {
  double phi = 0.0;        // roll angle of the grid [rad]
  double delta_deg = 0.0;  // elevon deflection [deg]

  bool operator==(const GridPose&) const = default;
};

// One row of the history (history.csv), at the end of a physical step (step 0: the start).
struct StepRecord {
  int step = 0;
  double tau = 0.0;
  double phi_deg = 0.0;
  double dphi_dtau = 0.0;  // [rad per unit tau]
  double Cl = 0.0;
  double delta_deg = 0.0;
  double CL = 0.0;
  double CD = 0.0;
  double Cn = 0.0;
  int inner_cycles = 0;                         // pseudo-time cycles the step used
  double inner_residual = 0.0;                  // RMS density residual of its last cycle
  double inner_drop_orders = 0.0;               // log10(residual of U^n / last residual)
  std::optional<double> breakdown_port_x;       // x / c_r, none over the wing
  std::optional<double> breakdown_starboard_x;  // x / c_r, none over the wing

  bool operator==(const StepRecord&) const = default;
};

// The steps of `history` that used all time.inner_max_cycles and so may have stopped short of
// their inner convergence (step 0, the start, has no inner cycles).
inline int steps_at_inner_max_cycles(std::span<const StepRecord> history, int inner_max_cycles) {
  return static_cast<int>(std::ranges::count_if(history, [&](const StepRecord& r) {
    return r.step > 0 && r.inner_cycles >= inner_max_cycles;
  }));
}

struct SimulationState {
  int step = 0;                     // physical steps taken; tau = step * time.dtau
  dynamics::RollHistory roll;       // roll state and C_l at levels n and n - 1
  GridPose pose;                    // the grid at level n
  GridPose pose_prev;               // the grid at level n - 1 (step > 0 only)
  Array3<Cons> U;                   // cell states at level n (interior cells)
  Array3<Cons> U_prev;              // cell states at level n - 1 (step > 0 only; else empty)
  std::vector<StepRecord> history;  // rows 0 .. step
  // The level-2 hysteresis model's relays, one per hysteresis loop of its table (0: the up
  // sweep's branch, 1: the down sweep's); empty for the other engines. Level 2 has no flow:
  // U, U_prev and the poses stay empty.
  std::vector<int> branches;

  bool operator==(const SimulationState&) const = default;
};

}  // namespace rollsim::flow
