// SPDX-License-Identifier: MIT
// A request's JSON body: an object of known members, parsed with the nesting check of every
// JSON the server reads; refusals name the member.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "http/httplib.hpp"

namespace rollsim::server {

// The body as a JSON object with no member but `known`: 400 if it is not JSON, 422 otherwise.
nlohmann::json body_object(const httplib::Request& req,
                           std::initializer_list<std::string_view> known);

// The member `key` of `body`, a string of 1 to `max_size` characters, else a 422 naming it.
std::string string_member(const nlohmann::json& body, const std::string& key, std::size_t max_size);

}  // namespace rollsim::server
