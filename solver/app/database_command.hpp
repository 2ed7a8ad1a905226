// SPDX-License-Identifier: MIT
// `rollsim database`: the aerodynamic database of a case (flow/aero_database.hpp), one item at a
// time with a progress line and a checkpoint after each, then database.h5, points.csv and the
// level-2 table as table.json, and a JSON result line.
#pragma once

#include <CLI/CLI.hpp>

namespace rollsim::app {

void add_database_command(CLI::App& app);

}  // namespace rollsim::app
