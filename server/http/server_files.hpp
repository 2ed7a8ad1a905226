// SPDX-License-Identifier: MIT
// Files that requests make the server write: a remote worker's uploads (checkpoints, databases),
// whose body is the file, and the directories for them and for backups.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <set>
#include <string>

#include "http/httplib.hpp"
#include "store/job_queue.hpp"

namespace rollsim::server {

// Directories made, their entries made durable like a file's own.
void make_directories(const std::filesystem::path& dir);

// The files being uploaded: a retry that overtakes its original waits for it, as both would
// write the same temporary file.
struct Uploads {
  std::mutex mutex;
  std::condition_variable done;
  std::set<std::string> paths;
};

// The lease of an upload: the run of its path and the token in its X-Lease-Token header.
Lease upload_lease(const httplib::Request& req);

// The X-Content-SHA256 header: 64 lower-case hex digits, else a 400 naming it.
std::string upload_sha256(const httplib::Request& req);

// An upload's body written to `path` atomically, its SHA-256 checked against `sha`; returns its
// bytes. `limit` is the largest upload, for the 413's message.
std::int64_t receive_file(httplib::Response& res,
                          const httplib::ContentReader& read,
                          const std::string& path,
                          const std::string& sha,
                          Uploads& uploads,
                          std::int64_t limit);

}  // namespace rollsim::server
