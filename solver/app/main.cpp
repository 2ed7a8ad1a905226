// SPDX-License-Identifier: MIT
// rollsim: the solver's command line.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "app/database_command.hpp"
#include "app/grid_command.hpp"
#include "app/run_command.hpp"
#include "app/steady_command.hpp"

int main(int argc, char** argv) {
  CLI::App app{"rollsim: coupled CFD / roll dynamics of a free-to-roll delta wing"};
  app.require_subcommand(1);
  rollsim::app::add_grid_command(app);
  rollsim::app::add_steady_command(app);
  rollsim::app::add_run_command(app);
  rollsim::app::add_database_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "rollsim: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
