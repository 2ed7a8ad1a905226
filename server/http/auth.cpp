// SPDX-License-Identifier: MIT
#include "http/auth.hpp"

#include <algorithm>
#include <cctype>

#include "http/problem_details.hpp"

namespace rollsim::server {

bool bearer_matches(std::string_view authorization, std::string_view token) {
  constexpr std::string_view kScheme = "bearer ";
  if (authorization.size() < kScheme.size()) return false;
  for (std::size_t n = 0; n < kScheme.size(); ++n) {
    if (std::tolower(static_cast<unsigned char>(authorization[n])) != kScheme[n]) return false;
  }
  std::string_view credentials = authorization.substr(kScheme.size());
  credentials.remove_prefix(std::min(credentials.find_first_not_of(' '), credentials.size()));
  return !token.empty() && credentials == token;
}

void require_bearer(const httplib::Request& req, httplib::Response& res, const std::string& token) {
  if (token.empty() || bearer_matches(req.get_header_value("Authorization"), token)) return;
  res.set_header("WWW-Authenticate", "Bearer");
  throw ApiError(401, "Unauthorized", "this server requires a bearer token for writes");
}

}  // namespace rollsim::server
