// SPDX-License-Identifier: MIT
// The case's JSON keys, the only place they live: one field list per struct, walked by both the
// reader and the writer, so a key cannot be read without being written or refused.
#include "case/case_json.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <optional>
#include <ranges>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "dynamics/level2.hpp"
#include "io/sha256.hpp"

namespace rollsim {
namespace {

using nlohmann::json;

// The field lists take the struct const (writing) or not (reading).
template <class T, class U>
concept ConstOr = std::same_as<std::remove_const_t<T>, U>;

void fields(ConstOr<GridSettings> auto& s, auto&& field) {
  field("preset", s.preset);
  field("dims", s.dims);
  field("farfield_upstream", s.farfield_upstream);
  field("wake_length", s.wake_length);
}

void fields(ConstOr<FlowSettings> auto& s, auto&& field) {
  field("mach", s.mach);
  field("alpha_deg", s.alpha_deg);
  field("gamma", s.gamma);
}

void fields(ConstOr<Dissipation> auto& s, auto&& field) {
  field("vis2", s.vis2);
  field("vis4", s.vis4);
}

void fields(ConstOr<UpwindSettings> auto& s, auto&& field) {
  field("entropy_fix", s.entropy_fix);
  field("muscl_kappa", s.muscl_kappa);
  field("limiter_epsilon", s.limiter_epsilon);
}

void fields(ConstOr<MatrixSettings> auto& s, auto&& field) {
  field("acoustic_floor", s.acoustic_floor);
  field("convective_floor", s.convective_floor);
}

void fields(ConstOr<MultigridSettings> auto& s, auto&& field) {
  field("levels", s.levels);
  field("cycle", s.cycle);
  field("pre_sweeps", s.pre_sweeps);
  field("post_sweeps", s.post_sweeps);
  field("coarse_vis2", s.coarse_vis2);
}

void fields(ConstOr<LuSgsSettings> auto& s, auto&& field) {
  field("cfl", s.cfl);
  field("omega", s.omega);
}

void fields(ConstOr<NumericsSettings> auto& s, auto&& field) {
  field("scheme", s.scheme);
  field("dissipation", s.dissipation);
  field("upwind", s.upwind);
  field("matrix", s.matrix);
  field("cfl", s.cfl);
  field("smoothing", s.smoothing);
  field("smoother", s.smoother);
  field("lu_sgs", s.lu_sgs);
  field("multigrid", s.multigrid);
}

void fields(ConstOr<StoredRestart> auto& s, auto&& field) {
  field("run", s.run);
  field("sha256", s.sha256);
}

void fields(ConstOr<SteadySettings> auto& s, auto&& field) {
  field("phi_deg", s.phi_deg);
  field("delta_deg", s.delta_deg);
  field("max_cycles", s.max_cycles);
  field("residual_drop", s.residual_drop);
  field("drop_from", s.drop_from);
  field("restart", s.restart);
  field("restart_from", s.restart_from);
}

void fields(ConstOr<TimeSettings> auto& s, auto&& field) {
  field("dtau", s.dtau);
  field("tau_end", s.tau_end);
  field("inner_max_cycles", s.inner_max_cycles);
  field("inner_residual_drop", s.inner_residual_drop);
  field("inner_cl_change", s.inner_cl_change);
  field("inner_start", s.inner_start);
  field("inner_anderson_depth", s.inner_anderson_depth);
  field("inner_multigrid", s.inner_multigrid);
}

void fields(ConstOr<MotionSettings> auto& s, auto&& field) {
  field("coupling", s.coupling);
  field("phi0_deg", s.phi0_deg);
  field("dphi0_dtau", s.dphi0_dtau);
  field("inertia", s.inertia);
  field("rho_inf", s.rho_inf);
  field("s_ref", s.s_ref);
  field("l_ref", s.l_ref);
  field("amplitude_deg", s.amplitude_deg);
  field("reduced_frequency", s.reduced_frequency);
}

void fields(ConstOr<ScheduleSegment> auto& s, auto&& field) {
  field("type", s.kind);
  field("tau_start", s.tau_start);
  field("tau_end", s.tau_end);
  field("delta_start_deg", s.delta_start_deg);
  field("delta_end_deg", s.delta_end_deg);
  field("amplitude_deg", s.amplitude_deg);
}

void fields(ConstOr<ScheduleSettings> auto& s, auto&& field) {
  field("preset", s.preset);
  field("bump_amplitude", s.bump_amplitude);
  field("segments", s.segments);
}

void fields(ConstOr<OutputSettings> auto& s, auto&& field) {
  field("checkpoint_every", s.checkpoint_every);
  field("progress_every", s.progress_every);
  field("snapshot_tau", s.snapshot_tau);
}

void fields(ConstOr<dynamics::TableBranch> auto& s, auto&& field) {
  field("cl", s.cl);
  field("cl_delta", s.cl_delta);
}

void fields(ConstOr<dynamics::AeroTable> auto& s, auto&& field) {
  field("alpha_deg", s.alpha_deg);
  field("mach", s.mach);
  field("phi_deg", s.phi_deg);
  field("up", s.up);
  field("down", s.down);
  field("clp", s.clp);
}

void fields(ConstOr<ModelSettings> auto& s, auto&& field) {
  field("engine", s.engine);
  field("database", s.database);
  field("table_branch", s.table_branch);
  field("hysteresis_tolerance", s.hysteresis_tolerance);
  field("table", s.table);
}

void fields(ConstOr<DatabaseSettings> auto& s, auto&& field) {
  field("phi_min_deg", s.phi_min_deg);
  field("phi_max_deg", s.phi_max_deg);
  field("phi_step_deg", s.phi_step_deg);
  field("delta_deg", s.delta_deg);
  field("damping_amplitude_deg", s.damping_amplitude_deg);
  field("damping_reduced_frequency", s.damping_reduced_frequency);
  field("damping_periods", s.damping_periods);
  field("damping_free_decay", s.damping_free_decay);
}

void fields(ConstOr<CaseSpec> auto& s, auto&& field) {
  field("name", s.name);
  field("grid", s.grid);
  field("flow", s.flow);
  field("numerics", s.numerics);
  field("steady", s.steady);
  field("time", s.time);
  field("motion", s.motion);
  field("schedule", s.schedule);
  field("output", s.output);
  field("model", s.model);
  field("database", s.database);
}

// A struct with a field list: read and written as a JSON object.
template <class T>
concept Record = requires(T& record) {
  fields(record, [](const char*, const auto&) {});
};

template <class E>
struct EnumName {
  E value;
  const char* name;
};

constexpr EnumName<SchemeKind> kSchemeNames[] = {{SchemeKind::kJst, "jst"},
                                                 {SchemeKind::kRoeMuscl, "roe-muscl"},
                                                 {SchemeKind::kJstMatrix, "jst-matrix"}};
constexpr EnumName<SmootherKind> kSmootherNames[] = {{SmootherKind::kRk5, "rk5"},
                                                     {SmootherKind::kLuSgs, "lu-sgs"}};
constexpr EnumName<InnerStartKind> kInnerStartNames[] = {
    {InnerStartKind::kPrevious, "previous"}, {InnerStartKind::kExtrapolated, "extrapolated"}};
constexpr EnumName<DropFromKind> kDropFromNames[] = {{DropFromKind::kStart, "start"},
                                                     {DropFromKind::kFreeStream, "free-stream"}};
constexpr EnumName<CycleKind> kCycleNames[] = {{CycleKind::kV, "V"}, {CycleKind::kW, "W"}};
constexpr EnumName<CouplingKind> kCouplingNames[] = {
    {CouplingKind::kTransferMatrix, "transfer-matrix"},
    {CouplingKind::kTrapezoidal, "trapezoidal"},
    {CouplingKind::kBdf2, "bdf2"},
    {CouplingKind::kPrescribed, "prescribed"},
    {CouplingKind::kFixed, "fixed"}};
constexpr EnumName<EngineKind> kEngineNames[] = {
    {EngineKind::kLevel3, "level3"},
    {EngineKind::kLevel2, "level2"},
    {EngineKind::kLevel2Hysteresis, "level2-hysteresis"},
    {EngineKind::kDatabase, "database"}};
constexpr EnumName<TableBranchKind> kTableBranchNames[] = {{TableBranchKind::kOutward, "outward"},
                                                           {TableBranchKind::kUp, "up"},
                                                           {TableBranchKind::kDown, "down"}};
constexpr EnumName<SegmentKind> kSegmentNames[] = {
    {SegmentKind::kHold, "hold"}, {SegmentKind::kRamp, "ramp"}, {SegmentKind::kBump, "bump"}};

// Chosen by the enum type: the argument only selects the overload.
std::span<const EnumName<SchemeKind>> names_of(SchemeKind) { return kSchemeNames; }
std::span<const EnumName<SmootherKind>> names_of(SmootherKind) { return kSmootherNames; }
std::span<const EnumName<CycleKind>> names_of(CycleKind) { return kCycleNames; }
std::span<const EnumName<DropFromKind>> names_of(DropFromKind) { return kDropFromNames; }
std::span<const EnumName<InnerStartKind>> names_of(InnerStartKind) { return kInnerStartNames; }
std::span<const EnumName<CouplingKind>> names_of(CouplingKind) { return kCouplingNames; }
std::span<const EnumName<SegmentKind>> names_of(SegmentKind) { return kSegmentNames; }
std::span<const EnumName<EngineKind>> names_of(EngineKind) { return kEngineNames; }
std::span<const EnumName<TableBranchKind>> names_of(TableBranchKind) { return kTableBranchNames; }

template <class T>
concept Scalar = std::is_arithmetic_v<T> || std::same_as<T, std::string>;

template <class T>
concept Enum = std::is_enum_v<T>;

template <class T>
concept Sequence = std::ranges::range<T> && !std::same_as<T, std::string>;

// Writing.

template <Scalar T>
json encode(const T& value) {
  return value;
}

template <Enum E>
json encode(E value) {
  for (const auto& entry : names_of(value)) {
    if (entry.value == value) return entry.name;
  }
  throw std::invalid_argument("case: enum value " + std::to_string(static_cast<int>(value)) +
                              " has no name");
}

template <Record T>
json encode(const T& record);

template <Sequence S>
json encode(const S& sequence) {
  json out = json::array();
  for (const auto& element : sequence) out.push_back(encode(element));
  return out;
}

template <class T>
json encode(const std::optional<T>& value) {
  return value ? encode(*value) : json(nullptr);
}

template <Record T>
json encode(const T& record) {
  json out = json::object();
  fields(record, [&out](const char* key, const auto& member) { out[key] = encode(member); });
  return out;
}

// Reading.

std::string join(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

[[noreturn]] void fail(const std::string& path, const std::string& problem) {
  throw std::invalid_argument((path.empty() ? std::string("case") : path) + ": " + problem);
}

// The offending value as the user wrote it, cut short so a misplaced object stays readable.
std::string shown(const json& j) {
  constexpr std::size_t kMaxChars = 60;
  const std::string text = j.dump();
  return text.size() <= kMaxChars ? text : text.substr(0, kMaxChars) + "...";
}

[[noreturn]] void wrong_type(const std::string& path, const char* expected, const json& got) {
  fail(path, std::string("expected ") + expected + ", got " + shown(got));
}

void decode(const json& j, const std::string& path, double& value) {
  if (!j.is_number()) wrong_type(path, "a number", j);
  value = j.get<double>();
}

void decode(const json& j, const std::string& path, int& value) {
  if (!j.is_number_integer()) wrong_type(path, "an integer", j);
  const bool fits = j.is_number_unsigned() ? std::in_range<int>(j.get<std::uint64_t>())
                                           : std::in_range<int>(j.get<std::int64_t>());
  if (!fits) fail(path, shown(j) + " is out of the integer range");
  value = j.get<int>();
}

void decode(const json& j, const std::string& path, bool& value) {
  if (!j.is_boolean()) wrong_type(path, "true or false", j);
  value = j.get<bool>();
}

void decode(const json& j, const std::string& path, std::string& value) {
  if (!j.is_string()) wrong_type(path, "a string", j);
  value = j.get<std::string>();
}

template <Enum E>
void decode(const json& j, const std::string& path, E& value) {
  if (!j.is_string()) wrong_type(path, "a string", j);
  const std::string& name = j.get_ref<const std::string&>();
  std::string known;
  for (const auto& entry : names_of(value)) {
    if (name == entry.name) {
      value = entry.value;
      return;
    }
    known += known.empty() ? "" : ", ";
    known += entry.name;
  }
  fail(path, "'" + name + "' is not one of " + known);  // quoted as grid.preset's message is
}

template <Record T>
void decode(const json& j, const std::string& path, T& record);

template <class T, std::size_t N>
void decode(const json& j, const std::string& path, std::array<T, N>& value) {
  if (!j.is_array() || j.size() != N) {
    wrong_type(path, ("an array of " + std::to_string(N) + " elements").c_str(), j);
  }
  for (std::size_t n = 0; n < N; ++n) decode(j[n], path + "[" + std::to_string(n) + "]", value[n]);
}

template <class T>
void decode(const json& j, const std::string& path, std::vector<T>& value) {
  if (!j.is_array()) wrong_type(path, "an array", j);
  value.assign(j.size(), T{});
  for (std::size_t n = 0; n < j.size(); ++n) {
    decode(j[n], path + "[" + std::to_string(n) + "]", value[n]);
  }
}

// null stands for "absent", as to_json writes it.
template <class T>
void decode(const json& j, const std::string& path, std::optional<T>& value) {
  if (j.is_null()) {
    value.reset();
    return;
  }
  decode(j, path, value.emplace());
}

// Present keys overwrite the defaults already in `record`; keys not in its field list are refused.
template <Record T>
void decode(const json& j, const std::string& path, T& record) {
  if (!j.is_object()) wrong_type(path, "an object", j);
  std::vector<std::string> known;
  fields(record, [&](const char* key, auto& member) {
    known.emplace_back(key);
    if (const auto it = j.find(key); it != j.end()) decode(*it, join(path, key), member);
  });
  for (const auto& item : j.items()) {
    if (std::find(known.begin(), known.end(), item.key()) != known.end()) continue;
    std::string list;
    for (const std::string& key : known) list += (list.empty() ? "" : ", ") + key;
    fail(join(path, item.key()), "unknown key (known: " + list + ")");
  }
}

// The node at a dotted path, const or not; every key on the way must exist.
template <class Json>
Json& walk(Json& root, std::string_view dotted) {
  Json* node = &root;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = dotted.find('.', start);
    const std::string key(dotted.substr(start, dot - start));  // to the end for npos
    const auto it = node->find(key);  // end() for a node that is not an object
    if (it == node->end()) fail(std::string(dotted), "unknown key '" + key + "'");
    node = &*it;
    if (dot == std::string_view::npos) return *node;
    // An absent optional object (null) has no keys to reach into.
    if (node->is_null()) {
      fail(std::string(dotted.substr(0, dot)), "is null: set it as a whole, as a JSON object");
    }
    start = dot + 1;
  }
}

}  // namespace

CaseSpec parse_case(const nlohmann::json& j) {
  CaseSpec spec;
  decode(j, "", spec);
  validate(spec);
  return spec;
}

nlohmann::json parse_json_text(std::string_view text) {
  // nlohmann's parser is iterative, but the walks of the document it builds recurse: the depth
  // is counted before, skipping strings (where brackets are text).
  int depth = 0;
  bool in_string = false;
  for (std::size_t n = 0; n < text.size(); ++n) {
    const char c = text[n];
    if (in_string) {
      if (c == '\\') {
        ++n;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth) {
        throw std::invalid_argument("nested deeper than " + std::to_string(kMaxJsonDepth) +
                                    " arrays and objects at byte " + std::to_string(n));
      }
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return json::parse(text);
}

CaseSpec parse_case_text(std::string_view text) {
  json j;
  try {
    j = parse_json_text(text);
  } catch (const std::exception& e) {  // too deep, parse_error, or out_of_range for 1e400
    throw std::invalid_argument(std::string("case: not valid JSON: ") + e.what());
  }
  return parse_case(j);
}

nlohmann::json to_json(const CaseSpec& spec) { return encode(spec); }

nlohmann::json to_json(const dynamics::AeroTable& table) { return encode(table); }

namespace {

json finite_or_null(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

}  // namespace

nlohmann::json to_json(const dynamics::HysteresisLoop& loop) {
  return {{"phi_low_deg", finite_or_null(loop.phi_low_deg)},
          {"phi_high_deg", finite_or_null(loop.phi_high_deg)},
          {"max_cl_difference", loop.max_cl_difference}};
}

nlohmann::json to_json(const dynamics::StaticEquilibrium& e) {
  return {{"branch", std::string(dynamics::branch_name(e.branch))},
          {"phi_deg", e.phi_deg},
          {"slope_per_rad", finite_or_null(e.slope_per_rad)},
          {"stable", e.stable},
          {"branch_only", e.branch_only}};
}

dynamics::AeroTable parse_table(const nlohmann::json& j) {
  dynamics::AeroTable table;
  decode(j, "model.table", table);
  dynamics::validate_table(table);
  return table;
}

std::string_view engine_name(EngineKind engine) {
  for (const auto& entry : kEngineNames) {
    if (entry.value == engine) return entry.name;
  }
  throw std::invalid_argument("case: engine " + std::to_string(static_cast<int>(engine)) +
                              " has no name");
}

std::string_view model_version(EngineKind engine) {
  switch (engine) {
    case EngineKind::kLevel3:
      return "rollsim-level3/1";
    case EngineKind::kLevel2:
    case EngineKind::kLevel2Hysteresis:
      return "rollsim-level2/1";
    case EngineKind::kDatabase:
      return "rollsim-database/1";
  }
  throw std::invalid_argument("case: engine " + std::to_string(static_cast<int>(engine)) +
                              " has no model version");
}

namespace {

// The model version joins the case in each fingerprint: a build whose numerics give other
// histories for the same case must not resume its checkpoints or match its results.
std::string fingerprint_of(const CaseSpec& spec, const nlohmann::json& j) {
  return io::sha256_hex(std::string(model_version(spec.model.engine)) + "\n" + j.dump());
}

}  // namespace

std::string case_fingerprint(const CaseSpec& spec) { return fingerprint_of(spec, to_json(spec)); }

std::string run_fingerprint(const CaseSpec& spec) {
  nlohmann::json j = to_json(spec);
  j.erase("name");
  j.erase("output");
  j["time"].erase("tau_end");
  // Settings another engine reads: a level-3 run in a study that compares it with the table
  // models is the same run as without the table.
  const EngineKind engine = spec.model.engine;
  if (engine != EngineKind::kLevel2 && engine != EngineKind::kLevel2Hysteresis) {
    for (const char* key : {"database", "table", "table_branch", "hysteresis_tolerance"}) {
      j["model"].erase(key);
    }
  }
  if (engine != EngineKind::kDatabase) j.erase("database");
  return fingerprint_of(spec, j);
}

nlohmann::json get_path(const nlohmann::json& j, std::string_view dotted) {
  return walk(j, dotted);
}

void set_path(nlohmann::json& j, std::string_view dotted, nlohmann::json value) {
  walk(j, dotted) = std::move(value);
}

}  // namespace rollsim
