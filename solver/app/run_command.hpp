// SPDX-License-Identifier: MIT
// `rollsim run`: one coupled free-to-roll simulation from its steady start (or its newest
// checkpoint with --resume) to time.tau_end, with progress lines, history.csv and history.h5,
// checkpoints every output.checkpoint_every steps and on SIGTERM or SIGINT, surface C_p snapshots
// at output.snapshot_tau, and a JSON summary line. A run stopped by a signal exits with
// 128 + the signal after its checkpoint.
#pragma once

#include <CLI/CLI.hpp>

namespace rollsim::app {

void add_run_command(CLI::App& app);

}  // namespace rollsim::app
