// SPDX-License-Identifier: MIT
// ParaView collection files (.pvd): a time series of data files, each with its time.
#pragma once

#include <string>
#include <vector>

namespace rollsim::io {

struct PvdEntry {
  double timestep = 0.0;
  std::string file;  // relative to the .pvd's directory

  bool operator==(const PvdEntry&) const = default;
};

// The entries of a collection written by write_pvd, in file order; none if there is no file.
// Throws std::runtime_error naming the file if it is not such a collection.
std::vector<PvdEntry> read_pvd(const std::string& path);

// Writes the collection atomically. Throws std::invalid_argument for a file name that is empty
// or not plain XML text.
void write_pvd(const std::string& path, const std::vector<PvdEntry>& entries);

// Adds the entry to the collection at `path` (replacing one of the same file, so that a step
// written again is listed once) and rewrites it in the order of the timesteps.
void add_to_pvd(const std::string& path, const PvdEntry& entry);

}  // namespace rollsim::io
