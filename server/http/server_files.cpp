// SPDX-License-Identifier: MIT
#include "http/server_files.hpp"

#include <algorithm>
#include <fstream>
#include <string_view>
#include <vector>

#include "http/problem_details.hpp"
#include "http/request_params.hpp"
#include "io/atomic_file.hpp"
#include "io/sha256.hpp"

namespace rollsim::server {
namespace {

constexpr std::string_view kLeaseHeader = "X-Lease-Token";
constexpr std::string_view kShaHeader = "X-Content-SHA256";

bool is_sha256_hex(const std::string& text) {
  return text.size() == 64 && std::all_of(text.begin(), text.end(), [](char c) {
           return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
         });
}

class UploadSlot {
 public:
  UploadSlot(Uploads& uploads, std::string path) : uploads_(uploads), path_(std::move(path)) {
    std::unique_lock lock(uploads_.mutex);
    uploads_.done.wait(lock, [this] { return !uploads_.paths.count(path_); });
    uploads_.paths.insert(path_);
  }
  ~UploadSlot() {
    {
      std::lock_guard lock(uploads_.mutex);
      uploads_.paths.erase(path_);
    }
    uploads_.done.notify_all();
  }
  UploadSlot(const UploadSlot&) = delete;
  UploadSlot& operator=(const UploadSlot&) = delete;

 private:
  Uploads& uploads_;
  std::string path_;
};

}  // namespace

void make_directories(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> made;
  for (std::filesystem::path d = dir; !std::filesystem::exists(d); d = d.parent_path()) {
    made.push_back(d);
  }
  std::filesystem::create_directories(dir);
  for (const std::filesystem::path& d : made) io::fsync_directory(d.parent_path().string());
}

Lease upload_lease(const httplib::Request& req) {
  const Lease lease{id_of(req), req.get_header_value(std::string(kLeaseHeader).c_str())};
  if (lease.token.empty()) {
    throw ApiError(400,
                   "Missing header",
                   std::string(kLeaseHeader) + ": the lease token is required",
                   {{std::string(kLeaseHeader), "required"}});
  }
  return lease;
}

std::string upload_sha256(const httplib::Request& req) {
  const std::string sha = req.get_header_value(std::string(kShaHeader).c_str());
  if (!is_sha256_hex(sha)) {
    throw ApiError(400,
                   "Invalid header",
                   std::string(kShaHeader) + ": must be 64 lower-case hex digits",
                   {{std::string(kShaHeader), "not a SHA-256"}});
  }
  return sha;
}

std::int64_t receive_file(httplib::Response& res,
                          const httplib::ContentReader& read,
                          const std::string& path,
                          const std::string& sha,
                          Uploads& uploads,
                          std::int64_t limit) {
  make_directories(std::filesystem::path(path).parent_path());
  const UploadSlot slot(uploads, path);
  std::int64_t bytes = 0;
  io::write_atomically(path, [&](const std::string& temporary) {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    const bool complete = read([&](const char* data, std::size_t size) {
      out.write(data, static_cast<std::streamsize>(size));
      bytes += static_cast<std::int64_t>(size);
      return static_cast<bool>(out);
    });
    out.close();
    if (!out) throw std::runtime_error(temporary + ": cannot write the upload");
    if (!complete) {
      throw res.status == 413
          ? ApiError(413,
                     "Payload too large",
                     "an upload may have at most " + std::to_string(limit) + " bytes")
          : ApiError(400, "Incomplete body", "the upload ended before its Content-Length");
    }
    if (io::sha256_file_hex(temporary) != sha) {
      throw ApiError(422,
                     "Checksum mismatch",
                     "the body's SHA-256 is not the one in " + std::string(kShaHeader),
                     {{std::string(kShaHeader), "does not match the body"}});
    }
  });
  return bytes;
}

}  // namespace rollsim::server
