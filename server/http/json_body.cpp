// SPDX-License-Identifier: MIT
#include "http/json_body.hpp"

#include <algorithm>

#include "case/case_json.hpp"
#include "http/problem_details.hpp"

namespace rollsim::server {

using json = nlohmann::json;

json body_object(const httplib::Request& req, std::initializer_list<std::string_view> known) {
  json body;
  try {
    body = parse_json_text(req.body);
  } catch (const std::exception& e) {
    throw ApiError(
        400, "Invalid JSON", std::string("the request body: ") + e.what(), {{"", "not JSON"}});
  }
  if (!body.is_object()) {
    throw ApiError(
        422, "Invalid body", "the request body must be a JSON object", {{"", "not an object"}});
  }
  for (const auto& [key, value] : body.items()) {
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      throw ApiError(422, "Invalid body", key + ": not a member of this body", {{key, "unknown"}});
    }
  }
  return body;
}

std::string string_member(const json& body, const std::string& key, std::size_t max_size) {
  const auto it = body.find(key);
  if (it == body.end() || !it->is_string() || it->get<std::string>().empty() ||
      it->get<std::string>().size() > max_size) {
    throw ApiError(422,
                   "Invalid body",
                   key + ": must be a string of 1 to " + std::to_string(max_size) + " characters",
                   {{key, "not a string of the right length"}});
  }
  return it->get<std::string>();
}

}  // namespace rollsim::server
