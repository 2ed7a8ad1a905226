// SPDX-License-Identifier: MIT
// An optional value as JSON: the value, or null when there is none (the API's "none").
#pragma once

#include <nlohmann/json.hpp>
#include <optional>

namespace rollsim::server {

template <class T>
nlohmann::json json_or_null(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json();
}

}  // namespace rollsim::server
