// SPDX-License-Identifier: MIT
#include "http/request_params.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "http/problem_details.hpp"

namespace rollsim::server {

std::int64_t id_of(const httplib::Request& req) {
  const std::string text = req.matches[1].str();
  if (text.size() > 18) throw ApiError(404, "Not found", "no resource " + text.substr(0, 40));
  return std::stoll(text);
}

std::optional<std::string> text_param(const httplib::Request& req, const std::string& key) {
  if (!req.has_param(key.c_str())) return std::nullopt;
  return req.get_param_value(key.c_str());
}

std::optional<std::string> enum_param(const httplib::Request& req,
                                      const std::string& key,
                                      const std::vector<std::string>& values) {
  const std::optional<std::string> text = text_param(req, key);
  if (text && std::find(values.begin(), values.end(), *text) == values.end()) {
    std::string list;
    for (const std::string& v : values) list += (list.empty() ? "" : ", ") + v;
    throw ApiError(400,
                   "Invalid query parameter",
                   key + " '" + *text + "' is not one of " + list,
                   {{key, "one of " + list}});
  }
  return text;
}

std::optional<double> number_param(const httplib::Request& req, const std::string& key) {
  const std::optional<std::string> text = text_param(req, key);
  if (!text) return std::nullopt;
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(*text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text->size() || !std::isfinite(v)) {
    throw ApiError(
        400, "Invalid query parameter", key + " must be a number", {{key, "not a number"}});
  }
  return v;
}

std::optional<std::int64_t> int_param(const httplib::Request& req,
                                      const std::string& key,
                                      std::int64_t min,
                                      std::int64_t max) {
  const std::optional<std::string> text = text_param(req, key);
  if (!text) return std::nullopt;
  std::size_t used = 0;
  std::int64_t v = 0;
  try {
    v = std::stoll(*text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text->size() || text->empty() || v < min || v > max) {
    throw ApiError(
        400,
        "Invalid query parameter",
        key + " must be an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]",
        {{key, "not an integer in range"}});
  }
  return v;
}

std::optional<std::int64_t> id_param(const httplib::Request& req, const std::string& key) {
  return int_param(req, key, 1, std::numeric_limits<std::int64_t>::max());
}

}  // namespace rollsim::server
