// SPDX-License-Identifier: MIT
// Study documents (schema/study.schema.json) checked and expanded into the runs they stand for:
// one resolved case per point of the design, each built by the solver's own case parser.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace rollsim::server {

// The study document (service.md, "Studies"), a JSON object:
//
//   name         required non-empty string
//   description  optional string: what the study reproduces
//   case         required: the base case, a (partial) case object (schema/case.schema.json);
//                missing keys take the case parser's defaults. Its model.engine says what
//                computes each run (a variable may step it); a case whose model.database names a
//                stored database gets that database's table as model.table.
//   method       optional; absent, the study is one run of the base case. An object with
//     type       "list" | "multidim" | "centered" | "vector" (Dakota's parameter studies)
//     variables  non-empty array of {"path": dotted path into the case, e.g.
//                "numerics.dissipation.vis4", ...}; no path twice, nor one inside another.
//                A variable with "values" (a non-empty array of distinct JSON values) is
//                discrete: it is given by value and stepped by index in "values"; any other
//                is continuous and must hold a number in the case. A continuous variable of an
//                integer case field takes integers only, and steps that divide evenly.
//     and, by type (Dakota's keyword names; all required):
//     list       "list_of_points": [[v0, v1, ...], ...], one value per variable per point
//                (a discrete variable's value must be one of its values)
//     multidim   "partitions": [p0, p1, ...] >= 0; a continuous variable carries
//                "lower_bound" <= "upper_bound" and takes p + 1 evenly spaced values from lower
//                to upper (p = 0: the lower bound); a discrete one takes its values at indices
//                j (n - 1) / p, and p must divide n - 1 for n values. Points: every
//                combination, the first variable varying fastest; prod(p_i + 1) of them.
//     centered   every variable carries "initial_point" (discrete: one of its values);
//                "step_vector": [s0, ...] (discrete: an integer index step),
//                "steps_per_variable": [n0, ...] >= 0. Points: the centre first, then for each
//                variable in order the centre with that variable at initial + i s for
//                i = -n, ..., -1, 1, ..., n (Dakota's ParamStudy::centered_loop); 1 + 2 sum(n_i).
//     vector     every variable carries "initial_point"; "final_point": [f0, ...],
//                "num_steps": n >= 0. Points: n + 1 from the initial to the final point in equal
//                steps (discrete: equal index steps, which n must divide).
//
// A study has at most kMaxStudyRuns runs, and no two runs of the same case.

// A study may queue at most this many runs: more is almost surely a mistake in the design.
inline constexpr int kMaxStudyRuns = 1000;

// One thing wrong with a study. `path` is a JSON path in the study document
// ("method.list_of_points[1][0]", "case.numerics.dissipation.vis4", "method.variables[0].path";
// "" for the document itself); `detail` says what is wrong.
struct FieldProblem {
  std::string path;
  std::string detail;

  bool operator==(const FieldProblem&) const = default;
};

// A study refused: every problem found (at least one). what() is the first as "path: detail".
class StudyError : public std::runtime_error {
 public:
  explicit StudyError(std::vector<FieldProblem> problems);

  const std::vector<FieldProblem>& problems() const { return problems_; }

 private:
  std::vector<FieldProblem> problems_;
};

struct ExpandedRun {
  int index;                  // 0, 1, ... in the method's order
  nlohmann::json parameters;  // object: variable path -> its value in this run ({} without method)
  nlohmann::json case_json;   // the resolved case: to_json(parse_case(...)), every key present
  std::string fingerprint;    // case_fingerprint_sha256(case_json)
  std::string engine;         // the case's model.engine
  int steps_total = 0;        // physical steps to tau_end; a database run's items
};

struct Study {
  std::string name;
  std::string description;             // "" when the document has none
  std::string engine;                  // its runs' engines, distinct, in order: "level3, level2"
  nlohmann::json document;             // the document as given
  std::string spec_hash;               // SHA-256 of document.dump(): sorted keys, shortest numbers
  std::string method;                  // the method's type; "" when the document has no method
  std::vector<std::string> variables;  // the variables' case paths, in order
  std::vector<ExpandedRun> runs;
};

// The table (model.table's JSON) of stored database `id`, nullopt if there is none.
using DatabaseTables = std::function<std::optional<nlohmann::json>(int id)>;

// A stored run's steady solution, as a case's steady.restart_from is resolved into.
struct StoredSteady {
  std::string path;     // the file, in the server's data directory
  std::string sha256;   // its registered SHA-256, which it has
  nlohmann::json grid;  // the run's resolved case's grid object
};

// The steady solution of stored run `id`; throws std::invalid_argument saying why there is none
// to start from ("run 7 has not succeeded: it is running").
using SteadySolutions = std::function<StoredSteady(int id)>;

// Checks the whole document and expands it; throws StudyError naming every problem found, so a
// study is either expanded entirely or refused. `tables` resolves model.database into its table,
// `steady` steady.restart_from into the file (steady.restart) and its SHA-256; without one, a
// case that names such a thing is refused.
Study expand_study(const nlohmann::json& document,
                   const DatabaseTables& tables = {},
                   const SteadySolutions& steady = {});

// The same from text; text that is not JSON is one problem with path "" and the parser's message.
Study expand_study_text(std::string_view text,
                        const DatabaseTables& tables = {},
                        const SteadySolutions& steady = {});

// The run's fingerprint: run_fingerprint (case/case_json.hpp: SHA-256 of the model version and
// the canonical case without its name, output settings and tau_end), the identity its
// checkpoints carry, for the server and the worker alike.
std::string case_fingerprint_sha256(const nlohmann::json& resolved_case);

}  // namespace rollsim::server
