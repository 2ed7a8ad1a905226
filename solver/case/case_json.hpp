// SPDX-License-Identifier: MIT
// A case as JSON: parsing with path-named errors, the resolved case written back, its
// fingerprint, and dotted-path access for studies that vary one key.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "case/case.hpp"

namespace rollsim::dynamics {
struct HysteresisLoop;
struct StaticEquilibrium;
}  // namespace rollsim::dynamics

namespace rollsim {

// The deepest nesting of arrays and objects that JSON text from a user may have: far beyond any
// case or study, and shallow enough that the recursive walks of a document (copy, dump, compare)
// cannot overflow the stack.
inline constexpr int kMaxJsonDepth = 64;

// JSON text parsed after a check of its nesting; text nested deeper than kMaxJsonDepth throws
// std::invalid_argument naming the byte where it gets too deep, text that is not JSON throws
// nlohmann::json::exception (parse_error, or out_of_range for 1e400).
nlohmann::json parse_json_text(std::string_view text);

// Reads a case: missing keys take their defaults; an unknown key, a value of the wrong type
// (2.5 for an integer), an unknown enum name or a value out of range (validate) throws
// std::invalid_argument whose message starts with the key's path ("flow.mach: ...").
CaseSpec parse_case(const nlohmann::json& j);

// The same from text; text that is not JSON throws "case: not valid JSON: ...".
CaseSpec parse_case_text(std::string_view text);

// The resolved case: every key present (grid.dims null when absent), so that
// parse_case(to_json(c)) == c.
nlohmann::json to_json(const CaseSpec& spec);

// The table as the case key model.table holds it (a database's table.json).
nlohmann::json to_json(const dynamics::AeroTable& table);

// What a table says (dynamics/level2.hpp), as rollsim database and the service report it. JSON
// has no infinity: an open loop end and the slope of a jump are null.
nlohmann::json to_json(const dynamics::HysteresisLoop& loop);
nlohmann::json to_json(const dynamics::StaticEquilibrium& equilibrium);

// A table as model.table holds it, checked as the case parser checks it (paths "model.table.*").
dynamics::AeroTable parse_table(const nlohmann::json& j);

// The case value of an engine ("level3", "level2", ...).
std::string_view engine_name(EngineKind engine);

// Named in every fingerprint, one per engine: changed whenever the numerics change what a case
// of that engine computes.
std::string_view model_version(EngineKind engine);

// SHA-256 (64 hex digits) of model_version and to_json(spec).dump(): it covers every field, name
// included, and is stable because that dump has sorted keys and shortest round-trip numbers.
std::string case_fingerprint(const CaseSpec& spec);

// The fingerprint of what decides a run's history: the case without its name, its output
// settings, time.tau_end and the settings of other engines (a level-3 run's model.table) (a run may
// be extended, or its checkpoints made more often, and still continue the same history). A
// checkpoint resumes only a case with the same one.
std::string run_fingerprint(const CaseSpec& spec);

// The value at a dotted object path ("numerics.dissipation.vis4"); throws std::invalid_argument
// naming the path if a key on it does not exist.
nlohmann::json get_path(const nlohmann::json& j, std::string_view dotted);

// Replaces the value at an existing dotted path, so apply it to a resolved case (to_json); a key
// that does not exist throws, naming the path. The value is checked when the result is parsed.
void set_path(nlohmann::json& j, std::string_view dotted, nlohmann::json value);

}  // namespace rollsim
