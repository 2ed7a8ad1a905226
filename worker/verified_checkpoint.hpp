// SPDX-License-Identifier: MIT
// The checkpoint a claimed run resumes from: the newest registered one whose file can be had
// (fetched into the run directory if it is elsewhere), has its registered SHA-256, reads back
// and carries the run's fingerprint. Each one passed over is logged with the reason.
#pragma once

#include <cstdio>
#include <exception>
#include <filesystem>
#include <optional>
#include <string>

#include "io/sha256.hpp"
#include "run_backend.hpp"

namespace rollsim::worker {

// The step of DIR/checkpoints/step-<digits>.h5.
inline int step_of_checkpoint(const std::string& path) {
  const std::string name = std::filesystem::path(path).stem().string();
  return std::stoi(name.substr(name.find('-') + 1));
}

// `read(path)` reads one checkpoint (io::read_checkpoint, io::read_database_checkpoint): any
// type with meta.fingerprint.
template <class Read>
auto newest_verified(RunBackend& backend,
                     const server::Lease& lease,
                     const std::string& dir,
                     const std::string& fingerprint,
                     Read read) -> std::optional<decltype(read(std::string()))> {
  for (const server::CheckpointRow& row : backend.checkpoints(lease)) {
    const auto skip = [&](const std::string& why) {
      std::fprintf(stderr,
                   "worker: run %lld: checkpoint of step %d passed over: %s\n",
                   static_cast<long long>(lease.run_id),
                   row.step,
                   why.c_str());
    };
    std::string path;
    try {
      path = backend.fetch_checkpoint(lease, row, dir);
    } catch (const std::exception& e) {
      skip(e.what());
      continue;
    }
    if (!std::filesystem::exists(path)) {
      skip(path + " is missing");
      continue;
    }
    if (io::sha256_file_hex(path) != row.sha256) {
      skip(path + " does not have its registered SHA-256");
      continue;
    }
    try {
      auto c = read(path);
      if (c.meta.fingerprint != fingerprint) {
        skip("its fingerprint " + c.meta.fingerprint + " is not the run's " + fingerprint);
        continue;
      }
      return c;
    } catch (const std::exception& e) {
      skip(e.what());
    }
  }
  return std::nullopt;
}

}  // namespace rollsim::worker
