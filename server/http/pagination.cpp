// SPDX-License-Identifier: MIT
#include "http/pagination.hpp"

#include <limits>

#include "http/request_params.hpp"

namespace rollsim::server {

PageRequest page_of(const httplib::Request& req) {
  PageRequest p;
  p.page_size = static_cast<int>(int_param(req, "page_size", 1, 1000).value_or(50));
  p.after_id =
      int_param(req, "page_token", 0, std::numeric_limits<std::int64_t>::max()).value_or(0);
  return p;
}

nlohmann::json page_json(const Page& p) {
  return {{"items", p.items},
          {"next_page_token",
           p.next_page_token.empty() ? nlohmann::json() : nlohmann::json(p.next_page_token)}};
}

}  // namespace rollsim::server
