// SPDX-License-Identifier: MIT
// The solution a case's steady start begins from (steady.restart), read and checked: a file that
// cannot be used is an input error with the reason, which no retry would change.
#pragma once

#include <optional>

#include "case/case.hpp"
#include "io/solution_hdf5.hpp"

namespace rollsim::run {

// nullopt without steady.restart (the free stream). With steady.restart_from, the file must have
// its recorded SHA-256 (it may have changed since the service resolved it), and a restart_from
// that no one resolved into a file is refused. Throws InputError naming the key and the file.
std::optional<io::SolutionFile> read_steady_restart(const SteadySettings& steady);

}  // namespace rollsim::run
