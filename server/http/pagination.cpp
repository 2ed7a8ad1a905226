// SPDX-License-Identifier: MIT
#include "http/pagination.hpp"

#include <limits>

#include "http/openapi_schemas.hpp"
#include "http/request_params.hpp"

namespace rollsim::server {

namespace {

constexpr int kDefaultPageSize = 50;
constexpr int kMaxPageSize = 1000;

}  // namespace

PageRequest page_of(const httplib::Request& req) {
  PageRequest p;
  p.page_size =
      static_cast<int>(int_param(req, "page_size", 1, kMaxPageSize).value_or(kDefaultPageSize));
  p.after_id =
      int_param(req, "page_token", 0, std::numeric_limits<std::int64_t>::max()).value_or(0);
  return p;
}

std::vector<QueryParameter> page_parameters() {
  nlohmann::json size = oas::integer(1, kMaxPageSize);
  size["default"] = kDefaultPageSize;
  // The token is text, as next_page_token is, so that a client passes it on as it came.
  return {{"page_size", size, "Items per page"},
          {"page_token",
           {{"type", "string"}, {"pattern", "^[0-9]{1,18}$"}},
           "The next_page_token of the page before (the first page without it)"}};
}

nlohmann::json page_json(const Page& p) {
  return {{"items", p.items},
          {"next_page_token",
           p.next_page_token.empty() ? nlohmann::json() : nlohmann::json(p.next_page_token)}};
}

}  // namespace rollsim::server
