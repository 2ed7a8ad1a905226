// SPDX-License-Identifier: MIT
// A consistent copy of a study database while the server and its workers write to it, with
// SQLite's online backup API: every page in one step, that is within one read transaction,
// which in WAL mode sees the database as of its start and holds up no writer.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "store/db.hpp"

namespace rollsim::server {

// The target of a backup exists already: a backup never replaces a file.
struct BackupTargetExists : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Copies `source` to `target`, a new file in an existing directory, and returns its bytes. The
// copy is written to a temporary file beside the target, synced, and linked to the target's name
// (link(2) refuses an existing name, so no file is replaced, even by a backup racing this one).
// Throws BackupTargetExists, or std::runtime_error naming the file.
std::int64_t backup_database(Db& source, const std::string& target);

}  // namespace rollsim::server
