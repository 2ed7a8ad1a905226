// SPDX-License-Identifier: MIT
// Write-then-rename: a reader never sees a half-written file, and a crash leaves the old one.
#pragma once

#include <functional>
#include <string>

namespace rollsim::io {

// Calls write(temporary_path), fsyncs the temporary file, renames it to `path` and fsyncs the
// directory. The temporary file is removed if `write` throws.
void write_atomically(const std::string& path,
                      const std::function<void(const std::string& temporary_path)>& write);

// fsyncs a directory, so that the entries just made in it survive a crash.
void fsync_directory(const std::string& dir);

}  // namespace rollsim::io
