// SPDX-License-Identifier: MIT
// Writes need the bearer token when the server has one; reads do not.
#pragma once

#include <string>
#include <string_view>

#include "http/httplib.hpp"

namespace rollsim::server {

// Whether an Authorization header carries `token` in the Bearer scheme (its name is
// case-insensitive, RFC 9110 11.1).
bool bearer_matches(std::string_view authorization, std::string_view token);

// A 401 (ApiError, with WWW-Authenticate: Bearer on `res`) unless `req` carries `token`; an empty
// token (the server has none) admits every request.
void require_bearer(const httplib::Request& req, httplib::Response& res, const std::string& token);

}  // namespace rollsim::server
