// SPDX-License-Identifier: MIT
// What a request must be before any route sees it, checked on plain text by the route table:
// valid UTF-8 wherever the server reads text (a later dump of it as JSON would throw), and one
// sane Content-Length. Each check throws ApiError.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "http/problem_details.hpp"

namespace rollsim::server {

// 400 naming `where` (a query parameter, a header, "path", "body") and the first bad byte.
void require_utf8(std::string_view text, const std::string& where);

// The request path as decoded: UTF-8 without NUL (a %00 would cut a file name short).
void require_path(std::string_view path);

// The body's length from the values of every Content-Length header: 400 unless they are one
// decimal number (two differing values are ambiguous), 413 beyond `limit` bytes. Answered before
// the body is read, so that a bogus length costs no wait.
std::uint64_t content_length(const std::vector<std::string>& values, std::uint64_t limit);

}  // namespace rollsim::server
