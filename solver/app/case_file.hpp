// SPDX-License-Identifier: MIT
// Reading a case file for the commands: the case as JSON with every default filled in, to which
// the command's flags are applied (set_path) before the one parse that checks them all.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace rollsim::app {

// The resolved case of the file (the defaults when `path` is empty); throws naming the file.
nlohmann::json read_case_json(const std::string& path);

// Applies overrides "dotted.path=value"; the value is JSON (a number, true, "text", [1, 2]) or,
// if it does not parse as JSON, a string. Throws std::invalid_argument for a missing '='.
void apply_overrides(nlohmann::json& j, const std::vector<std::string>& overrides);

}  // namespace rollsim::app
