// SPDX-License-Identifier: MIT
// The study reader: its keys live here only (schema/study.schema.json documents them, a test
// keeps the two in step). Problems are collected, not thrown at the first, so that a refused
// study names everything wrong with it; the cases themselves are checked by the case parser.
#include "store/study_expander.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <utility>

#include "case/case.hpp"
#include "case/case_json.hpp"
#include "flow/aero_database.hpp"
#include "io/sha256.hpp"

namespace rollsim::server {
namespace {

using nlohmann::json;

constexpr std::string_view kStudyKeys[] = {"name", "description", "case", "method"};
// Without a case a study would run the defaults without saying so.
constexpr std::string_view kRequiredStudyKeys[] = {"name", "case"};

enum class MethodKind { kList, kMultidim, kCentered, kVector };

// Every method key is required, so one list serves for the known and the required keys.
constexpr std::string_view kListKeys[] = {"type", "variables", "list_of_points"};
constexpr std::string_view kMultidimKeys[] = {"type", "variables", "partitions"};
constexpr std::string_view kCenteredKeys[] = {
    "type", "variables", "step_vector", "steps_per_variable"};
constexpr std::string_view kVectorKeys[] = {"type", "variables", "final_point", "num_steps"};

constexpr std::string_view kListVariableKeys[] = {"path", "values"};
constexpr std::string_view kMultidimVariableKeys[] = {
    "path", "lower_bound", "upper_bound", "values"};
constexpr std::string_view kSteppedVariableKeys[] = {"path", "initial_point", "values"};

struct MethodType {
  MethodKind kind;
  std::string_view name;
  std::span<const std::string_view> keys;
  std::span<const std::string_view> variable_keys;
};

constexpr MethodType kMethodTypes[] = {
    {MethodKind::kList, "list", kListKeys, kListVariableKeys},
    {MethodKind::kMultidim, "multidim", kMultidimKeys, kMultidimVariableKeys},
    {MethodKind::kCentered, "centered", kCenteredKeys, kSteppedVariableKeys},
    {MethodKind::kVector, "vector", kVectorKeys, kSteppedVariableKeys},
};

class Problems {
 public:
  // A problem found twice (a bound shared by many points of a grid) is named once.
  void add(std::string path, std::string detail) {
    FieldProblem problem{std::move(path), std::move(detail)};
    if (std::find(list_.begin(), list_.end(), problem) == list_.end()) {
      list_.push_back(std::move(problem));
    }
  }
  bool empty() const { return list_.empty(); }
  void throw_if_any() {
    if (!list_.empty()) throw StudyError(std::move(list_));
  }

 private:
  std::vector<FieldProblem> list_;
};

std::string key_path(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string index_path(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

// The offending value as the user wrote it, cut short as the case parser does.
std::string shown(const json& j) {
  constexpr std::size_t kMaxChars = 60;
  const std::string text = j.dump();
  return text.size() <= kMaxChars ? text : text.substr(0, kMaxChars) + "...";
}

std::string joined(std::span<const std::string_view> names) {
  std::string out;
  for (const std::string_view name : names) {
    out += out.empty() ? "" : ", ";
    out += name;
  }
  return out;
}

bool contains(std::span<const std::string_view> names, std::string_view name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// The same words as the case parser's, so that both read alike in one problem list.
void check_keys(const json& object,
                const std::string& path,
                std::span<const std::string_view> known,
                Problems& problems) {
  for (const auto& item : object.items()) {
    if (!contains(known, item.key())) {
      problems.add(key_path(path, item.key()), "unknown key (known: " + joined(known) + ")");
    }
  }
}

void check_required(const json& object,
                    const std::string& path,
                    std::span<const std::string_view> required,
                    Problems& problems) {
  for (const std::string_view key : required) {
    if (!object.contains(std::string(key))) {
      problems.add(key_path(path, key), "required key is missing");
    }
  }
}

// The member, or null when absent (absent and null are told apart by the callers that care).
const json& member(const json& object, std::string_view key) {
  static const json kAbsent;
  const auto it = object.find(std::string(key));
  return it == object.end() ? kAbsent : *it;
}

std::string too_many_runs() {
  return "the design has more than " + std::to_string(kMaxStudyRuns) +
         " runs, the most a study may have";
}

// Counts are capped where they are read, added or multiplied, so no design size overflows.
std::int64_t capped(std::int64_t count) { return std::min<std::int64_t>(count, kMaxStudyRuns + 1); }

// A count (partitions, steps) >= 0, capped.
std::optional<std::int64_t> read_count(const json& j, const std::string& path, Problems& problems) {
  if (!j.is_number_integer()) {
    problems.add(path, "expected an integer, got " + shown(j));
    return std::nullopt;
  }
  if (j.is_number_unsigned()) {  // how the JSON parser stores every integer >= 0
    const std::uint64_t value = j.get<std::uint64_t>();
    return value > kMaxStudyRuns ? kMaxStudyRuns + 1 : static_cast<std::int64_t>(value);
  }
  const std::int64_t value = j.get<std::int64_t>();
  if (value < 0) {
    problems.add(path, shown(j) + " is below 0");
    return std::nullopt;
  }
  return capped(value);
}

// A variable of the method as read: where it points in the case and how it is stepped.
struct Variable {
  std::string case_path;   // "numerics.dissipation.vis4"
  std::string study_path;  // "method.variables[0]"
  json base;               // its value in the resolved base case
  json values;             // discrete: the values, stepped by index; null when continuous

  bool discrete() const { return values.is_array(); }
  bool integer() const { return base.is_number_integer(); }
};

// One value of a point and the place in the study it comes from, which problems name.
struct Coordinate {
  json value;
  std::string origin;
};

struct Point {
  std::vector<Coordinate> coordinates;
  std::string origin;  // named when the point repeats another
};

// A number for a continuous variable, in its case field's type: an integer field takes only
// integers (and of the case's integer range), so that every value stepped from them is one too.
std::optional<json> read_number(const json& j,
                                const std::string& path,
                                const Variable& v,
                                Problems& problems) {
  if (!j.is_number()) {
    problems.add(path, "expected a number, got " + shown(j));
    return std::nullopt;
  }
  if (!v.integer()) return json(j.get<double>());
  if (!j.is_number_integer()) {
    problems.add(path, v.case_path + " is an integer: expected an integer, got " + shown(j));
    return std::nullopt;
  }
  const bool fits = j.is_number_unsigned() ? std::in_range<int>(j.get<std::uint64_t>())
                                           : std::in_range<int>(j.get<std::int64_t>());
  if (!fits) {
    problems.add(path, shown(j) + " is out of the integer range");
    return std::nullopt;
  }
  return json(j.get<std::int64_t>());
}

// An integer index step for a discrete variable.
std::optional<std::int64_t> read_index_step(const json& j,
                                            const std::string& path,
                                            Problems& problems) {
  if (!j.is_number_integer() ||
      !(j.is_number_unsigned() ? std::in_range<int>(j.get<std::uint64_t>())
                               : std::in_range<int>(j.get<std::int64_t>()))) {
    problems.add(path, "expected an integer index step in values, got " + shown(j));
    return std::nullopt;
  }
  return j.get<std::int64_t>();
}

std::optional<std::int64_t> index_of(const Variable& v,
                                     const json& value,
                                     const std::string& path,
                                     Problems& problems) {
  for (std::size_t n = 0; n < v.values.size(); ++n) {
    if (v.values[n] == value) return static_cast<std::int64_t>(n);
  }
  problems.add(path, shown(value) + " is not one of " + key_path(v.study_path, "values"));
  return std::nullopt;
}

Coordinate value_at(const Variable& v, std::int64_t index) {
  const auto n = static_cast<std::size_t>(index);
  return {v.values[n], index_path(key_path(v.study_path, "values"), n)};
}

// from + (to - from) j / n, exact at both ends; in integers for an integer field, whose caller
// has checked that n divides the range.
json interpolate(
    const Variable& v, const json& from, const json& to, std::int64_t j, std::int64_t n) {
  if (j == 0) return from;
  if (j == n) return to;
  if (v.integer()) {
    const std::int64_t a = from.get<std::int64_t>();
    return a + (to.get<std::int64_t>() - a) / n * j;
  }
  const double a = from.get<double>();
  return a + (to.get<double>() - a) * static_cast<double>(j) / static_cast<double>(n);
}

// A method key holding one element per variable, or null (and a problem) if it is not one.
const json* per_variable(const json& method,
                         std::string_view key,
                         std::size_t count,
                         Problems& problems) {
  const json& array = member(method, key);
  if (!array.is_array() || array.size() != count) {
    problems.add(key_path("method", key),
                 "expected an array of " + std::to_string(count) +
                     " elements (one per variable), got " + shown(array));
    return nullptr;
  }
  return &array;
}

std::vector<Point> list_points(const json& method,
                               const std::vector<Variable>& vars,
                               Problems& problems) {
  const std::string path = "method.list_of_points";
  const json& points = member(method, "list_of_points");
  if (!points.is_array()) {
    problems.add(path, "expected an array of points, got " + shown(points));
    return {};
  }
  if (points.empty()) {
    problems.add(path, "no points: the study would run nothing");
    return {};
  }
  if (points.size() > static_cast<std::size_t>(kMaxStudyRuns)) {
    problems.add(path, too_many_runs());
    return {};
  }
  std::vector<Point> out;
  for (std::size_t p = 0; p < points.size(); ++p) {
    const std::string point_path = index_path(path, p);
    const json& point = points[p];
    if (!point.is_array() || point.size() != vars.size()) {
      problems.add(point_path,
                   "expected an array of " + std::to_string(vars.size()) +
                       " values (one per variable), got " + shown(point));
      continue;
    }
    Point next{{}, point_path};
    for (std::size_t k = 0; k < vars.size(); ++k) {
      const std::string value_path = index_path(point_path, k);
      if (vars[k].discrete()) index_of(vars[k], point[k], value_path, problems);
      next.coordinates.push_back({point[k], value_path});
    }
    out.push_back(std::move(next));
  }
  return out;
}

// The values a multidim variable takes along its axis, or none (and a problem).
std::vector<Coordinate> multidim_axis(const Variable& v,
                                      const json& raw,
                                      std::int64_t partitions,
                                      const std::string& partitions_path,
                                      Problems& problems) {
  std::vector<Coordinate> axis;
  if (v.discrete()) {
    const auto steps = static_cast<std::int64_t>(v.values.size()) - 1;
    if (partitions > 0 && (partitions > steps || steps % partitions != 0)) {
      problems.add(partitions_path,
                   std::to_string(partitions) + " partitions do not divide the " +
                       std::to_string(v.values.size()) + " values of " +
                       key_path(v.study_path, "values") + " evenly");
      return {};
    }
    for (std::int64_t j = 0; j <= partitions; ++j) {
      axis.push_back(value_at(v, partitions == 0 ? 0 : j * steps / partitions));
    }
    return axis;
  }
  const std::string lower_path = key_path(v.study_path, "lower_bound");
  const std::string upper_path = key_path(v.study_path, "upper_bound");
  const auto lower = read_number(member(raw, "lower_bound"), lower_path, v, problems);
  const auto upper = read_number(member(raw, "upper_bound"), upper_path, v, problems);
  if (!lower || !upper) return {};
  if (upper->get<double>() < lower->get<double>()) {
    problems.add(upper_path, shown(*upper) + " is below lower_bound " + shown(*lower));
    return {};
  }
  if (v.integer() && partitions > 0 &&
      (upper->get<std::int64_t>() - lower->get<std::int64_t>()) % partitions != 0) {
    problems.add(partitions_path,
                 std::to_string(partitions) + " partitions do not divide " + shown(*lower) +
                     " to " + shown(*upper) + " evenly, and " + v.case_path + " is an integer");
    return {};
  }
  for (std::int64_t j = 0; j <= partitions; ++j) {
    const std::string origin = j == 0 ? lower_path : j == partitions ? upper_path : partitions_path;
    axis.push_back({interpolate(v, *lower, *upper, j, partitions), origin});
  }
  return axis;
}

std::vector<Point> multidim_points(const json& method,
                                   const json& raw_variables,
                                   const std::vector<Variable>& vars,
                                   Problems& problems) {
  const json* partitions = per_variable(method, "partitions", vars.size(), problems);
  if (!partitions) return {};
  std::vector<std::int64_t> counts;
  for (std::size_t k = 0; k < vars.size(); ++k) {
    const auto p = read_count((*partitions)[k], index_path("method.partitions", k), problems);
    if (p) counts.push_back(*p);
  }
  if (counts.size() != vars.size()) return {};
  std::int64_t total = 1;
  for (const std::int64_t p : counts) total = capped(total * (p + 1));
  if (total > kMaxStudyRuns) {
    problems.add("method.partitions", too_many_runs());
    return {};
  }
  std::vector<std::vector<Coordinate>> axes;
  for (std::size_t k = 0; k < vars.size(); ++k) {
    axes.push_back(multidim_axis(
        vars[k], raw_variables[k], counts[k], index_path("method.partitions", k), problems));
  }
  if (std::any_of(axes.begin(), axes.end(), [](const auto& axis) { return axis.empty(); })) {
    return {};
  }
  std::vector<Point> out;
  for (std::int64_t n = 0; n < total; ++n) {
    Point next{{}, "method.partitions"};
    std::int64_t rest = n;  // the first variable varies fastest
    for (const auto& axis : axes) {
      const auto size = static_cast<std::int64_t>(axis.size());
      next.coordinates.push_back(axis[static_cast<std::size_t>(rest % size)]);
      rest /= size;
    }
    out.push_back(std::move(next));
  }
  return out;
}

std::vector<Point> centered_points(const json& method,
                                   const json& raw_variables,
                                   const std::vector<Variable>& vars,
                                   Problems& problems) {
  const json* step_vector = per_variable(method, "step_vector", vars.size(), problems);
  const json* steps_per_variable =
      per_variable(method, "steps_per_variable", vars.size(), problems);
  if (!step_vector || !steps_per_variable) return {};
  std::vector<std::int64_t> steps;
  for (std::size_t k = 0; k < vars.size(); ++k) {
    const auto n =
        read_count((*steps_per_variable)[k], index_path("method.steps_per_variable", k), problems);
    if (n) steps.push_back(*n);
  }
  if (steps.size() != vars.size()) return {};
  std::int64_t total = 1;
  for (const std::int64_t n : steps) total = capped(total + 2 * n);
  if (total > kMaxStudyRuns) {
    problems.add("method.steps_per_variable", too_many_runs());
    return {};
  }

  Point centre{{}, "method"};
  std::vector<json> increments;  // per variable: a value step, or an index step when discrete
  std::vector<std::int64_t> centre_index;  // per variable: the centre's index when discrete
  bool ok = true;
  for (std::size_t k = 0; k < vars.size(); ++k) {
    const Variable& v = vars[k];
    const std::string initial_path = key_path(v.study_path, "initial_point");
    const std::string step_path = index_path("method.step_vector", k);
    const json& initial = member(raw_variables[k], "initial_point");
    if (v.discrete()) {
      const auto index = index_of(v, initial, initial_path, problems);
      const auto step = read_index_step((*step_vector)[k], step_path, problems);
      if (!index || !step) {
        ok = false;
        continue;
      }
      if (*index - steps[k] * std::abs(*step) < 0 ||
          *index + steps[k] * std::abs(*step) >= static_cast<std::int64_t>(v.values.size())) {
        problems.add(index_path("method.steps_per_variable", k),
                     std::to_string(steps[k]) + " steps of " + std::to_string(*step) +
                         " from index " + std::to_string(*index) + " leave the " +
                         std::to_string(v.values.size()) + " values of " +
                         key_path(v.study_path, "values"));
        ok = false;
        continue;
      }
      centre.coordinates.push_back({initial, initial_path});
      increments.emplace_back(*step);
      centre_index.push_back(*index);
    } else {
      const auto value = read_number(initial, initial_path, v, problems);
      const auto step = read_number((*step_vector)[k], step_path, v, problems);
      if (!value || !step) {
        ok = false;
        continue;
      }
      centre.coordinates.push_back({*value, initial_path});
      increments.push_back(*step);
      centre_index.push_back(0);
    }
  }
  if (!ok) return {};

  std::vector<Point> out = {centre};
  for (std::size_t k = 0; k < vars.size(); ++k) {
    const Variable& v = vars[k];
    const std::string step_path = index_path("method.step_vector", k);
    for (std::int64_t i = -steps[k]; i <= steps[k]; ++i) {
      if (i == 0) continue;  // the centre, already first
      Point next = centre;
      next.origin = step_path;
      if (v.discrete()) {
        next.coordinates[k] = value_at(v, centre_index[k] + i * increments[k].get<std::int64_t>());
      } else if (v.integer()) {
        next.coordinates[k] = {
            centre.coordinates[k].value.get<std::int64_t>() + i * increments[k].get<std::int64_t>(),
            step_path};
      } else {
        next.coordinates[k] = {centre.coordinates[k].value.get<double>() +
                                   static_cast<double>(i) * increments[k].get<double>(),
                               step_path};
      }
      out.push_back(std::move(next));
    }
  }
  return out;
}

std::vector<Point> vector_points(const json& method,
                                 const json& raw_variables,
                                 const std::vector<Variable>& vars,
                                 Problems& problems) {
  const json* final_point = per_variable(method, "final_point", vars.size(), problems);
  const auto steps = read_count(member(method, "num_steps"), "method.num_steps", problems);
  if (!final_point || !steps) return {};
  if (*steps + 1 > kMaxStudyRuns) {
    problems.add("method.num_steps", too_many_runs());
    return {};
  }
  const std::int64_t n = *steps;
  std::vector<std::vector<Coordinate>> axes;
  for (std::size_t k = 0; k < vars.size(); ++k) {
    const Variable& v = vars[k];
    const std::string initial_path = key_path(v.study_path, "initial_point");
    const std::string final_path = index_path("method.final_point", k);
    const json& initial = member(raw_variables[k], "initial_point");
    const json& last = (*final_point)[k];
    std::vector<Coordinate> axis;
    if (v.discrete()) {
      const auto from = index_of(v, initial, initial_path, problems);
      const auto to = index_of(v, last, final_path, problems);
      if (!from || !to) continue;
      if (n > 0 && (*to - *from) % n != 0) {
        problems.add(final_path,
                     std::to_string(n) + " steps do not divide the " + std::to_string(*to - *from) +
                         " index steps from " + shown(initial) + " to " + shown(last) + " in " +
                         key_path(v.study_path, "values") + " evenly");
        continue;
      }
      for (std::int64_t j = 0; j <= n; ++j) {
        Coordinate c = value_at(v, n == 0 ? *from : *from + (*to - *from) / n * j);
        if (j == 0) c.origin = initial_path;
        if (j == n && n > 0) c.origin = final_path;
        axis.push_back(std::move(c));
      }
    } else {
      const auto from = read_number(initial, initial_path, v, problems);
      const auto to = read_number(last, final_path, v, problems);
      if (!from || !to) continue;
      if (v.integer() && n > 0 && (to->get<std::int64_t>() - from->get<std::int64_t>()) % n != 0) {
        problems.add(final_path,
                     std::to_string(n) + " steps do not divide " + shown(*from) + " to " +
                         shown(*to) + " evenly, and " + v.case_path + " is an integer");
        continue;
      }
      for (std::int64_t j = 0; j <= n; ++j) {
        const std::string origin = j == 0 ? initial_path : j == n ? final_path : "method.num_steps";
        axis.push_back({interpolate(v, *from, *to, j, n), origin});
      }
    }
    axes.push_back(std::move(axis));
  }
  if (axes.size() != vars.size()) return {};
  std::vector<Point> out;
  for (std::int64_t j = 0; j <= n; ++j) {
    Point next{{}, "method.final_point"};
    for (const auto& axis : axes) next.coordinates.push_back(axis[static_cast<std::size_t>(j)]);
    out.push_back(std::move(next));
  }
  return out;
}

// No two variables may address the same value: one inside the other would be set in an order
// the study does not say.
void check_paths(const std::vector<Variable>& vars, Problems& problems) {
  const auto inside = [](const std::string& inner, const std::string& outer) {
    return inner.size() > outer.size() && inner.starts_with(outer) && inner[outer.size()] == '.';
  };
  for (std::size_t k = 0; k < vars.size(); ++k) {
    for (std::size_t l = 0; l < k; ++l) {
      const std::string& a = vars[l].case_path;
      const std::string& b = vars[k].case_path;
      const std::string other = key_path(vars[l].study_path, "path");
      if (a == b) {
        problems.add(key_path(vars[k].study_path, "path"), "'" + b + "' repeats " + other);
      } else if (inside(a, b) || inside(b, a)) {
        problems.add(key_path(vars[k].study_path, "path"),
                     "'" + b + "' overlaps " + other + " '" + a + "'");
      }
    }
  }
}

// The method's variables as read; those that are not valid are left out, with their problems.
std::vector<Variable> read_variables(const json& raw,
                                     const MethodType& type,
                                     const json& resolved_base,
                                     Problems& problems) {
  const std::string path = "method.variables";
  if (!raw.is_array()) {
    problems.add(path, "expected an array of variables, got " + shown(raw));
    return {};
  }
  if (raw.empty()) problems.add(path, "no variables: a method varies at least one");
  std::vector<Variable> vars;
  for (std::size_t k = 0; k < raw.size(); ++k) {
    const std::string study_path = index_path(path, k);
    const json& variable = raw[k];
    if (!variable.is_object()) {
      problems.add(study_path, "expected an object, got " + shown(variable));
      continue;
    }
    check_keys(variable, study_path, type.variable_keys, problems);
    const json& case_path = member(variable, "path");
    const std::string path_path = key_path(study_path, "path");
    if (!variable.contains("path")) {
      problems.add(path_path, "required key is missing");
      continue;
    }
    if (!case_path.is_string() || case_path.get_ref<const std::string&>().empty()) {
      problems.add(path_path, "expected a dotted path into the case, got " + shown(case_path));
      continue;
    }
    Variable v{case_path.get<std::string>(), study_path, {}, member(variable, "values")};
    try {
      v.base = get_path(resolved_base, v.case_path);
    } catch (const std::invalid_argument& e) {
      problems.add(path_path, e.what());
      continue;
    }
    bool ok = true;
    if (variable.contains("values")) {
      const std::string values_path = key_path(study_path, "values");
      if (!v.values.is_array() || v.values.empty()) {
        problems.add(values_path, "expected a non-empty array of values, got " + shown(v.values));
        ok = false;
      } else {
        for (std::size_t n = 0; n < v.values.size(); ++n) {
          for (std::size_t m = 0; m < n; ++m) {
            if (v.values[m] == v.values[n]) {
              problems.add(index_path(values_path, n),
                           shown(v.values[n]) + " repeats " + index_path(values_path, m));
              ok = false;
            }
          }
        }
      }
    }
    const bool has_bounds = variable.contains("lower_bound") || variable.contains("upper_bound");
    if (type.kind == MethodKind::kMultidim) {
      if (variable.contains("values") && has_bounds) {
        problems.add(study_path, "has both values and bounds: give one or the other");
        ok = false;
      } else if (!variable.contains("values")) {
        for (const std::string_view bound : {"lower_bound", "upper_bound"}) {
          if (!variable.contains(std::string(bound))) {
            problems.add(key_path(study_path, bound), "required key is missing (or give values)");
            ok = false;
          }
        }
      }
    }
    if ((type.kind == MethodKind::kCentered || type.kind == MethodKind::kVector) &&
        !variable.contains("initial_point")) {
      problems.add(key_path(study_path, "initial_point"), "required key is missing");
      ok = false;
    }
    if (type.kind != MethodKind::kList && !variable.contains("values") && !v.base.is_number()) {
      problems.add(study_path,
                   v.case_path + " holds " + shown(v.base) +
                       ", not a number: list its values to step through them");
      ok = false;
    }
    if (ok) vars.push_back(std::move(v));
  }
  check_paths(vars, problems);
  return vars;
}

// The study path to name for a case the parser refused: the value of the variable whose case
// path the message starts with, else the first value that differs from the base case's.
std::string blame(const std::string& message,
                  const Point& point,
                  const std::vector<Variable>& vars) {
  const std::string case_path = message.substr(0, message.find(": "));
  for (std::size_t k = 0; k < vars.size(); ++k) {
    const std::string& p = vars[k].case_path;
    if (case_path == p || case_path.starts_with(p + ".") || case_path.starts_with(p + "[")) {
      return point.coordinates[k].origin;
    }
  }
  for (std::size_t k = 0; k < vars.size(); ++k) {
    if (point.coordinates[k].value != vars[k].base) return point.coordinates[k].origin;
  }
  return point.origin;
}

// What a run's progress counts to: physical steps, or a database's items.
int steps_of(const CaseSpec& spec) {
  if (spec.model.engine == EngineKind::kDatabase) return flow::DatabaseBuilder(spec).items_total();
  return static_cast<int>(physical_steps(spec.time));
}

// The stored database a case names (model.database, a positive id), if any.
std::optional<int> named_database(const json& case_json) {
  const auto model = case_json.find("model");
  if (model == case_json.end() || !model->is_object()) return std::nullopt;
  const auto id = model->find("database");
  if (id == model->end() || !id->is_number_integer() || id->get<std::int64_t>() <= 0 ||
      id->get<std::int64_t>() > std::numeric_limits<int>::max()) {
    return std::nullopt;  // the case parser names what is wrong with it
  }
  return id->get<int>();
}

// model.table becomes the table of the database model.database names: that id is the table's
// identity, so a variable that steps it steps the table too. Throws std::invalid_argument
// "model.database: ..." (a case path) for an id that names no stored database.
void fill_table(json& case_json, const DatabaseTables& tables) {
  const std::optional<int> id = named_database(case_json);
  if (!id) return;
  std::optional<json> table = tables ? tables(*id) : std::nullopt;
  if (!table) {
    throw std::invalid_argument("model.database: " + std::to_string(*id) +
                                " is not a stored database with a table");
  }
  case_json["model"]["table"] = std::move(*table);
}

// A base case that names a database and writes a table too must write that database's table:
// the study would otherwise run another table than the one it shows.
std::optional<FieldProblem> check_given_table(const json& case_json, const DatabaseTables& tables) {
  const std::optional<int> id = named_database(case_json);
  if (!id || !tables) return std::nullopt;
  const json& model = case_json["model"];
  if (!model.contains("table") || model["table"].is_null()) return std::nullopt;
  const std::optional<json> stored = tables(*id);
  if (stored && *stored != model["table"]) {
    return FieldProblem{"case.model.table",
                        "is not the table of database " + std::to_string(*id) +
                            " (model.database); give one or the other"};
  }
  return std::nullopt;
}

// steady.restart_from resolved into the stored run's file (steady.restart) and its SHA-256: the
// record the run keeps of what it starts from. The path is the server's, never the study's.
// Throws std::invalid_argument naming the key.
void resolve_restart(CaseSpec& spec, const SteadySolutions& steady) {
  if (!spec.steady.restart_from) return;
  StoredRestart& from = *spec.steady.restart_from;
  const std::string run = "run " + std::to_string(from.run);
  const auto refuse = [](const std::string& detail) {
    throw std::invalid_argument("steady.restart_from: " + detail);
  };
  if (!spec.steady.restart.empty()) {
    throw std::invalid_argument(
        "steady.restart: give steady.restart_from or steady.restart, not both");
  }
  if (spec.model.engine != EngineKind::kLevel3) {
    refuse("a " + std::string(engine_name(spec.model.engine)) +
           " run has no steady start (model.engine)");
  }
  if (!steady) refuse("there are no stored runs here to start from");
  StoredSteady stored;
  try {
    stored = steady(from.run);
  } catch (const std::invalid_argument& e) {
    refuse(e.what());
  }
  const json grid = to_json(spec)["grid"];
  if (stored.grid != grid) {
    refuse(run + " is on another grid, " + stored.grid.dump() + ", not " + grid.dump());
  }
  if (!from.sha256.empty() && from.sha256 != stored.sha256) {
    throw std::invalid_argument("steady.restart_from.sha256: is not that of " + run +
                                "'s steady solution, " + stored.sha256);
  }
  spec.steady.restart = stored.path;
  from.sha256 = stored.sha256;
}

std::vector<ExpandedRun> expand_points(const std::vector<Point>& points,
                                       const std::vector<Variable>& vars,
                                       const json& resolved_base,
                                       const DatabaseTables& tables,
                                       const SteadySolutions& steady,
                                       Problems& problems) {
  std::vector<ExpandedRun> runs;
  std::map<std::string, int> run_of_fingerprint;
  for (const Point& point : points) {
    json case_json = resolved_base;
    json parameters = json::object();
    for (std::size_t k = 0; k < vars.size(); ++k) {
      set_path(case_json, vars[k].case_path, point.coordinates[k].value);
      parameters[vars[k].case_path] = point.coordinates[k].value;
    }
    int steps = 0;
    try {
      fill_table(case_json, tables);  // a variable may name another database
      CaseSpec spec = parse_case(case_json);
      resolve_restart(spec, steady);  // ... or another run to start from
      steps = steps_of(spec);
      case_json = to_json(spec);
    } catch (const std::invalid_argument& e) {
      problems.add(blame(e.what(), point, vars), e.what());
      continue;
    }
    const int index = static_cast<int>(runs.size());
    std::string fingerprint = case_fingerprint_sha256(case_json);
    const auto [it, fresh] = run_of_fingerprint.emplace(fingerprint, index);
    if (!fresh) {
      problems.add(point.origin,
                   "run " + std::to_string(index) + " " + parameters.dump() +
                       " is the same case as run " + std::to_string(it->second) +
                       ": a study runs each case once");
    }
    std::string engine = case_json["model"]["engine"].get<std::string>();
    runs.push_back({index,
                    std::move(parameters),
                    std::move(case_json),
                    std::move(fingerprint),
                    std::move(engine),
                    steps});
  }
  return runs;
}

// The problem the case parser reported, as a path in the study: its message is "path: detail",
// path "case" for the case as a whole.
FieldProblem case_problem(const std::string& message) {
  const std::size_t colon = message.find(": ");
  const std::string path = message.substr(0, colon);
  const std::string detail = colon == std::string::npos ? message : message.substr(colon + 2);
  return {path == "case" ? "case" : "case." + path, detail};
}

void read_name(const json& document, Study& study, Problems& problems) {
  const json& name = member(document, "name");
  if (name.is_string() && !name.get_ref<const std::string&>().empty()) {
    study.name = name.get<std::string>();
  } else if (document.contains("name")) {
    problems.add("name", "expected a non-empty string, got " + shown(name));
  }
  const json& description = member(document, "description");
  if (description.is_string()) {
    study.description = description.get<std::string>();
  } else if (document.contains("description")) {
    problems.add("description", "expected a string, got " + shown(description));
  }
}

// The method's type, or null (and a problem).
const MethodType* read_type(const json& method, Problems& problems) {
  const json& type = member(method, "type");
  if (!method.contains("type")) {
    problems.add("method.type", "required key is missing");
    return nullptr;
  }
  if (!type.is_string()) {
    problems.add("method.type", "expected a string, got " + shown(type));
    return nullptr;
  }
  std::vector<std::string_view> names;
  for (const MethodType& known : kMethodTypes) {
    if (type.get_ref<const std::string&>() == known.name) return &known;
    names.push_back(known.name);
  }
  problems.add("method.type", "'" + type.get<std::string>() + "' is not one of " + joined(names));
  return nullptr;
}

}  // namespace

StudyError::StudyError(std::vector<FieldProblem> problems)
    : std::runtime_error([&] {
        const FieldProblem& first = problems.at(0);  // a refusal says why
        std::string text = (first.path.empty() ? "study" : first.path) + ": " + first.detail;
        if (problems.size() > 1) {
          text += " (and " + std::to_string(problems.size() - 1) + " more problems)";
        }
        return text;
      }()),
      problems_(std::move(problems)) {}

std::string case_fingerprint_sha256(const nlohmann::json& resolved_case) {
  return run_fingerprint(parse_case(resolved_case));
}

Study expand_study(const nlohmann::json& document,
                   const DatabaseTables& tables,
                   const SteadySolutions& steady_solutions) {
  Problems problems;
  if (!document.is_object()) {
    problems.add("", "expected a study object, got " + shown(document));
    problems.throw_if_any();
  }
  // Each run of a study may start from the same stored run: its file is read once.
  std::map<int, StoredSteady> seen;
  const SteadySolutions steady = !steady_solutions ? SteadySolutions() : [&](int id) {
    auto it = seen.find(id);
    if (it == seen.end()) it = seen.emplace(id, steady_solutions(id)).first;
    return it->second;
  };
  Study study;
  check_keys(document, "", kStudyKeys, problems);
  check_required(document, "", kRequiredStudyKeys, problems);
  read_name(document, study, problems);

  std::optional<json> base;
  if (document.contains("case")) {
    try {
      json given = document["case"];
      if (const std::optional<FieldProblem> p = check_given_table(given, tables)) {
        problems.add(p->path, p->detail);
      }
      fill_table(given, tables);
      const CaseSpec parsed = parse_case(given);
      CaseSpec resolved = parsed;
      resolve_restart(resolved, steady);  // each run resolves its own, which a variable may set
      base = to_json(parsed);
    } catch (const std::invalid_argument& e) {
      const FieldProblem problem = case_problem(e.what());
      problems.add(problem.path, problem.detail);
    }
  }
  // Every resolved case has the same keys, so the variables' paths can be checked against the
  // defaults while the base case is refused: the study's problems are all reported together.
  const json resolved_base = base ? *base : to_json(CaseSpec{});

  const MethodType* type = nullptr;
  std::vector<Variable> vars;
  if (document.contains("method")) {
    const json& method = document["method"];
    if (method.is_object()) {
      type = read_type(method, problems);
    } else {
      problems.add("method", "expected an object, got " + shown(method));
    }
    if (type) {
      check_keys(method, "method", type->keys, problems);
      check_required(method, "method", type->keys, problems);
      if (method.contains("variables")) {
        vars = read_variables(method["variables"], *type, resolved_base, problems);
      }
    }
  }
  problems.throw_if_any();

  std::vector<Point> points;
  if (type) {
    const json& method = document["method"];
    const json& raw = method["variables"];
    switch (type->kind) {
      case MethodKind::kList:
        points = list_points(method, vars, problems);
        break;
      case MethodKind::kMultidim:
        points = multidim_points(method, raw, vars, problems);
        break;
      case MethodKind::kCentered:
        points = centered_points(method, raw, vars, problems);
        break;
      case MethodKind::kVector:
        points = vector_points(method, raw, vars, problems);
        break;
    }
    problems.throw_if_any();
    study.method = type->name;
    for (const Variable& v : vars) study.variables.push_back(v.case_path);
  } else {
    points = {Point{{}, "case"}};
  }
  study.runs = expand_points(points, vars, resolved_base, tables, steady, problems);
  problems.throw_if_any();
  for (const ExpandedRun& run : study.runs) {
    if (study.engine.find(run.engine) == std::string::npos) {
      study.engine += (study.engine.empty() ? "" : ", ") + run.engine;
    }
  }

  study.document = document;
  study.spec_hash = io::sha256_hex(document.dump());
  return study;
}

Study expand_study_text(std::string_view text,
                        const DatabaseTables& tables,
                        const SteadySolutions& steady) {
  json document;
  try {
    document = parse_json_text(text);
  } catch (const std::exception& e) {  // too deep, parse_error, or out_of_range for 1e400
    throw StudyError({FieldProblem{"", std::string("not valid JSON: ") + e.what()}});
  }
  return expand_study(document, tables, steady);
}

}  // namespace rollsim::server
