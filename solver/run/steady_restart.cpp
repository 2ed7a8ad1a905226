// SPDX-License-Identifier: MIT
#include "run/steady_restart.hpp"

#include <exception>
#include <string>

#include "io/sha256.hpp"
#include "run/input_error.hpp"

namespace rollsim::run {

std::optional<io::SolutionFile> read_steady_restart(const SteadySettings& steady) {
  const std::optional<StoredRestart>& from = steady.restart_from;
  if (steady.restart.empty()) {
    if (!from) return std::nullopt;
    throw InputError("steady.restart_from: run " + std::to_string(from->run) +
                     " names a stored run, which the study service resolves into "
                     "steady.restart; outside the service give steady.restart, a file");
  }
  const std::string where = "steady.restart: " + steady.restart + ": ";
  try {
    if (from && !from->sha256.empty() && io::sha256_file_hex(steady.restart) != from->sha256) {
      throw InputError(where + "its SHA-256 is not " + from->sha256 + ", that of run " +
                       std::to_string(from->run) +
                       "'s steady solution (steady.restart_from.sha256): the file has changed");
    }
    return io::read_solution_hdf5(steady.restart);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(where + e.what());
  }
}

}  // namespace rollsim::run
