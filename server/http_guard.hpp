// SPDX-License-Identifier: MIT
// What a request must be before any route sees it, on plain text so that routes.cpp stays the
// only file with httplib: valid UTF-8 wherever the server reads text (a later dump of it as JSON
// would throw), one sane Content-Length, and the bearer token. Each check throws ApiError.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "api_error.hpp"

namespace rollsim::server {

// 400 naming `where` (a query parameter, a header, "path", "body") and the first bad byte.
void require_utf8(std::string_view text, const std::string& where);

// The request path as decoded: UTF-8 without NUL (a %00 would cut a file name short).
void require_path(std::string_view path);

// The body's length from the values of every Content-Length header: 400 unless they are one
// decimal number (two differing values are ambiguous), 413 beyond `limit` bytes. Answered before
// the body is read, so that a bogus length costs no wait.
std::uint64_t content_length(const std::vector<std::string>& values, std::uint64_t limit);

// Whether an Authorization header carries `token` in the Bearer scheme (its name is
// case-insensitive, RFC 9110 11.1).
bool bearer_matches(std::string_view authorization, std::string_view token);

}  // namespace rollsim::server
