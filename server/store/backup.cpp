// SPDX-License-Identifier: MIT
#include "store/backup.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <memory>

#include "io/atomic_file.hpp"

namespace rollsim::server {
namespace {

[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error(what + ": " + std::strerror(errno));
}

// An empty file of a name of its own beside `target`.
std::string make_temporary(const std::string& target) {
  std::string name = target + ".partial-XXXXXX";
  const int fd = mkstemp(name.data());
  if (fd < 0) fail(target + ": cannot create the copy");
  close(fd);
  return name;
}

// Every page of `source` into the empty database file `path`.
void copy_pages(Db& source, const std::string& path) {
  sqlite3* handle = nullptr;
  const int opened = sqlite3_open_v2(path.c_str(), &handle, SQLITE_OPEN_READWRITE, nullptr);
  const std::unique_ptr<sqlite3, decltype(&sqlite3_close)> copy(handle, sqlite3_close);
  if (opened != SQLITE_OK) {
    throw std::runtime_error(path + ": cannot open the copy: " + sqlite3_errstr(opened));
  }
  sqlite3_backup* backup = sqlite3_backup_init(copy.get(), "main", source.handle(), "main");
  if (!backup) throw std::runtime_error(path + ": " + sqlite3_errmsg(copy.get()));
  // -1: all pages at once. Pages taken step by step would start over whenever a worker wrote.
  const int stepped = sqlite3_backup_step(backup, -1);
  const int finished = sqlite3_backup_finish(backup);
  if (stepped != SQLITE_DONE || finished != SQLITE_OK) {
    throw std::runtime_error(source.path() + ": backup to " + path + " failed: " +
                             sqlite3_errstr(stepped != SQLITE_DONE ? stepped : finished));
  }
}

void fsync_file(const std::string& path) {
  const int fd = open(path.c_str(), O_RDONLY);
  if (fd < 0) fail(path + ": cannot open");
  const int synced = fsync(fd);
  close(fd);
  if (synced != 0) fail(path + ": cannot sync");
}

}  // namespace

std::int64_t backup_database(Db& source, const std::string& target) {
  namespace fs = std::filesystem;
  const auto exists = [&target] {
    return BackupTargetExists(target + " exists; a backup never replaces a file");
  };
  std::error_code ec;
  if (fs::exists(fs::symlink_status(target, ec))) throw exists();
  const std::string temporary = make_temporary(target);
  try {
    copy_pages(source, temporary);
    fsync_file(temporary);
    if (link(temporary.c_str(), target.c_str()) != 0) {
      if (errno == EEXIST) throw exists();
      fail(target + ": cannot name the copy");
    }
    fs::remove(temporary);
    const fs::path dir = fs::path(target).parent_path();
    io::fsync_directory(dir.empty() ? "." : dir.string());
    return static_cast<std::int64_t>(fs::file_size(target));
  } catch (...) {
    fs::remove(temporary, ec);
    throw;
  }
}

}  // namespace rollsim::server
