// SPDX-License-Identifier: MIT
// A file that the case names could not be used (missing, not a solution, another grid): the
// run cannot run, and a retry would fail the same way, unlike a failure of the machinery.
#pragma once

#include <stdexcept>

namespace rollsim::run {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace rollsim::run
