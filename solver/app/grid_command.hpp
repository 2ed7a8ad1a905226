// SPDX-License-Identifier: MIT
// `rollsim grid`: generate, optionally deflect, assess and write the C-O grid.
#pragma once

#include <CLI/CLI.hpp>

namespace rollsim::app {

// Adds the `grid` subcommand to `app`; its callback runs the command.
void add_grid_command(CLI::App& app);

}  // namespace rollsim::app
