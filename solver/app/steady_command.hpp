// SPDX-License-Identifier: MIT
// `rollsim steady`: one steady solution of a case, with progress lines, a JSON result line and
// the solution, surface pressure and convergence history as files.
#pragma once

#include <CLI/CLI.hpp>

namespace rollsim::app {

void add_steady_command(CLI::App& app);

}  // namespace rollsim::app
