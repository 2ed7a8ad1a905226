// SPDX-License-Identifier: MIT
// A request's parameters: the {id} of its path and the values of its query, each refused as
// problem details naming the parameter.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "http/httplib.hpp"

namespace rollsim::server {

// The {id} of the path (its first number); one too large to be any row's is simply not found.
std::int64_t id_of(const httplib::Request& req);

std::optional<std::string> text_param(const httplib::Request& req, const std::string& key);
// One of `values`, else a 400 that lists them.
std::optional<std::string> enum_param(const httplib::Request& req,
                                      const std::string& key,
                                      const std::vector<std::string>& values);
// A finite number, else a 400.
std::optional<double> number_param(const httplib::Request& req, const std::string& key);
// An integer in [min, max], else a 400.
std::optional<std::int64_t> int_param(const httplib::Request& req,
                                      const std::string& key,
                                      std::int64_t min,
                                      std::int64_t max);
// A row id given as a filter (study_id, run_id): an integer >= 1.
std::optional<std::int64_t> id_param(const httplib::Request& req, const std::string& key);

}  // namespace rollsim::server
