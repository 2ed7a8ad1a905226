// SPDX-License-Identifier: MIT
#include "http/http_guard.hpp"

#include <algorithm>
#include <optional>

namespace rollsim::server {
namespace {

// The offset of the first byte that does not belong to well-formed UTF-8 (RFC 3629: no
// overlong forms, no surrogates, nothing beyond U+10FFFF).
std::optional<std::size_t> invalid_utf8_at(std::string_view text) {
  const auto byte = [&](std::size_t n) { return static_cast<unsigned char>(text[n]); };
  std::size_t n = 0;
  while (n < text.size()) {
    const unsigned char c = byte(n);
    std::size_t length = 0;
    unsigned char lo = 0x80;
    unsigned char hi = 0xBF;
    if (c < 0x80) {
      length = 1;
    } else if (c >= 0xC2 && c <= 0xDF) {
      length = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      length = 3;
      lo = c == 0xE0 ? 0xA0 : 0x80;
      hi = c == 0xED ? 0x9F : 0xBF;
    } else if (c >= 0xF0 && c <= 0xF4) {
      length = 4;
      lo = c == 0xF0 ? 0x90 : 0x80;
      hi = c == 0xF4 ? 0x8F : 0xBF;
    } else {
      return n;
    }
    if (n + length > text.size()) return n;
    for (std::size_t k = 1; k < length; ++k) {
      const unsigned char next = byte(n + k);
      if (next < (k == 1 ? lo : 0x80) || next > (k == 1 ? hi : 0xBF)) return n;
    }
    n += length;
  }
  return std::nullopt;
}

}  // namespace

void require_utf8(std::string_view text, const std::string& where) {
  if (const std::optional<std::size_t> at = invalid_utf8_at(text)) {
    throw ApiError(400,
                   "Invalid UTF-8",
                   where + ": not UTF-8 at byte " + std::to_string(*at),
                   {{where, "invalid UTF-8 at byte " + std::to_string(*at)}});
  }
}

void require_path(std::string_view path) {
  require_utf8(path, "path");
  if (path.find('\0') != std::string_view::npos) {
    throw ApiError(400, "Invalid path", "the path contains a NUL byte", {{"path", "NUL byte"}});
  }
}

std::uint64_t content_length(const std::vector<std::string>& values, std::uint64_t limit) {
  const auto invalid = [](const std::string& detail) {
    return ApiError(
        400, "Invalid header", "Content-Length: " + detail, {{"Content-Length", detail}});
  };
  const std::string& first = values.at(0);
  if (std::any_of(values.begin(), values.end(), [&](const std::string& v) { return v != first; })) {
    throw invalid("differing values");
  }
  if (first.empty() || first.find_first_not_of("0123456789") != std::string::npos) {
    throw invalid("not a number of bytes");
  }
  // More than 19 digits would not fit a uint64_t, and is beyond any limit anyway.
  if (first.size() > 19 || std::stoull(first) > limit) {
    throw ApiError(413, "Payload too large", "the request body is too large");
  }
  return std::stoull(first);
}

}  // namespace rollsim::server
