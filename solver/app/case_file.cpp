// SPDX-License-Identifier: MIT
#include "app/case_file.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "case/case_json.hpp"

namespace rollsim::app {

nlohmann::json read_case_json(const std::string& path) {
  if (path.empty()) return to_json(CaseSpec{});
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read the case file");
  std::stringstream text;
  text << in.rdbuf();
  try {
    return to_json(parse_case_text(text.str()));
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

void apply_overrides(nlohmann::json& j, const std::vector<std::string>& overrides) {
  for (const std::string& o : overrides) {
    const std::size_t eq = o.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw std::invalid_argument("--set " + o + ": expected path=value");
    }
    const std::string value = o.substr(eq + 1);
    nlohmann::json v = nlohmann::json::parse(value, nullptr, false);
    set_path(j, o.substr(0, eq), v.is_discarded() ? nlohmann::json(value) : v);
  }
}

}  // namespace rollsim::app
