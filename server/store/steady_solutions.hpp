// SPDX-License-Identifier: MIT
// The steady solution of a stored run that a study may start from (case.steady.restart_from):
// found in the server's data directory, where its run's worker left it, and checked against its
// registered SHA-256, so that a study never names a file of its own choosing.
#pragma once

#include <cstdint>
#include <string>

#include "store/db.hpp"
#include "store/study_expander.hpp"

namespace rollsim::server {

// Where run `run_id`'s steady solution lives: DATA/runs/<id>/steady.h5, absolute.
std::string steady_solution_path(const std::string& data_dir, std::int64_t run_id);

// The steady solution of run `run_id` to start from; throws std::invalid_argument saying why
// there is none: no such run, not succeeded, no steady solution registered, its file missing,
// elsewhere or changed since.
StoredSteady steady_solution_to_start_from(Db& db, const std::string& data_dir, int run_id);

}  // namespace rollsim::server
