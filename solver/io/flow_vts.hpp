// SPDX-License-Identifier: MIT
// The flow of a level as a VTK XML structured grid, for ParaView to show the vortices.
#pragma once

#include <string>

#include "flow/flow_level.hpp"

namespace rollsim::io {

// The level's nodes (where its grid is: rolled, in a run) and per cell the cell arrays
// `density`, `velocity`, `pressure`, `mach`, `total_pressure_loss` (1 - p0 / p0_inf),
// `helicity` (normalized) and `vorticity`, in the free stream's axes and units, all from the
// level's U.
void write_flow_vts(const std::string& path, const flow::FlowLevel& level);

}  // namespace rollsim::io
