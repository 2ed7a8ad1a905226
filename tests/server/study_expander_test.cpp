// SPDX-License-Identifier: MIT
// Study documents: each method's points and their order, the identities, every refusal naming its
// study path, the files in studies/, and study.schema.json kept in step with the reader.
#include "store/study_expander.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "case/case_json.hpp"
#include "io/sha256.hpp"

namespace rollsim::server {
namespace {

using nlohmann::json;
using namespace nlohmann::literals;

std::string listed(const std::vector<FieldProblem>& problems) {
  std::ostringstream out;
  for (const FieldProblem& p : problems) out << "\n  '" << p.path << "': " << p.detail;
  return out.str();
}

// The problems a study is refused with (`steady` its stored runs to start from); none if it
// expands.
std::vector<FieldProblem> problems_of(const json& document, const SteadySolutions& steady = {}) {
  try {
    expand_study(document, {}, steady);
  } catch (const StudyError& e) {
    return e.problems();
  }
  return {};
}

// The study is refused, and one of its problems is at `path` with a detail starting `detail`.
::testing::AssertionResult refused_at(const json& document,
                                      std::string_view path,
                                      std::string_view detail = "",
                                      const SteadySolutions& steady = {}) {
  const std::vector<FieldProblem> problems = problems_of(document, steady);
  for (const FieldProblem& p : problems) {
    if (p.path == path && p.detail.starts_with(detail)) return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << "no problem at '" << path << "' starting '" << detail << "'; got:" << listed(problems);
}

// A study of the default case with this method.
json with_method(json method) {
  return {{"name", "test"}, {"case", json::object()}, {"method", std::move(method)}};
}

json with(json j, const std::string& pointer, json value) {
  j[json::json_pointer(pointer)] = std::move(value);
  return j;
}

json without(json j, const std::string& pointer) {
  const json::json_pointer p(pointer);
  j[p.parent_pointer()].erase(p.back());
  return j;
}

// One value per run: the case's value at a dotted path.
std::vector<json> values_at(const Study& study, std::string_view dotted) {
  std::vector<json> out;
  for (const ExpandedRun& run : study.runs) out.push_back(get_path(run.case_json, dotted));
  return out;
}

const json kVis4List = R"({
  "type": "list",
  "variables": [{"path": "numerics.dissipation.vis4"}],
  "list_of_points": [[2.0], [1.75]]
})"_json;

TEST(StudyExpander, WithoutMethodIsOneRunOfTheResolvedBaseCase) {
  const json document = {{"name", "baseline"}, {"case", {{"grid", {{"preset", "coarse"}}}}}};
  const Study study = expand_study(document);
  EXPECT_EQ(study.name, "baseline");
  EXPECT_EQ(study.description, "");
  EXPECT_EQ(study.engine, "level3");
  EXPECT_EQ(study.method, "");
  EXPECT_TRUE(study.variables.empty());
  EXPECT_EQ(study.document, document);
  ASSERT_EQ(study.runs.size(), 1u);
  EXPECT_EQ(study.runs[0].index, 0);
  EXPECT_EQ(study.runs[0].parameters, json::object());
  EXPECT_EQ(study.runs[0].case_json, to_json(parse_case(document["case"])));
  EXPECT_EQ(study.runs[0].case_json["numerics"]["dissipation"]["vis4"], 2.0) << "a default";
  EXPECT_EQ(study.runs[0].engine, "level3");
  EXPECT_EQ(study.runs[0].steps_total, 800) << "tau 400 in steps of 0.5";
}

// A three-point table, as a database's table.json holds it; `shift` tells two apart.
json table_json(double shift) {
  return {{"alpha_deg", 17.0},
          {"mach", 0.5},
          {"phi_deg", {-10.0, 0.0, 10.0}},
          {"up", {{"cl", {0.01 + shift, 0.0, -0.01}}, {"cl_delta", {0.05, 0.06, 0.05}}}},
          {"down", {{"cl", {0.01, 0.0, -0.01 - shift}}, {"cl_delta", {0.05, 0.06, 0.05}}}},
          {"clp", -0.2}};
}

// Databases 3 and 4 exist.
std::optional<json> stored_tables(int id) {
  if (id == 3) return table_json(0.0);
  if (id == 4) return table_json(0.005);
  return std::nullopt;
}

TEST(StudyExpander, ResolvesANamedDatabaseIntoEachRunsTable) {
  const json document = R"({"name": "models", "case": {"grid": {"preset": "coarse"},
      "model": {"engine": "level2", "database": 3}},
      "method": {"type": "list", "variables": [{"path": "model.database", "values": [3, 4]},
                                               {"path": "model.engine",
                                                "values": ["level2", "level2-hysteresis"]}],
                 "list_of_points": [[3, "level2"], [4, "level2-hysteresis"]]}})"_json;
  const Study study = expand_study(document, stored_tables);
  ASSERT_EQ(study.runs.size(), 2u);
  EXPECT_EQ(study.runs[0].case_json["model"]["table"], table_json(0.0));
  EXPECT_EQ(study.runs[1].case_json["model"]["table"], table_json(0.005)) << "the point's own";
  EXPECT_EQ(study.runs[0].engine, "level2");
  EXPECT_EQ(study.runs[1].engine, "level2-hysteresis");
  EXPECT_EQ(study.engine, "level2, level2-hysteresis");
  EXPECT_NE(study.runs[0].fingerprint, study.runs[1].fingerprint);
}

TEST(StudyExpander, RefusesADatabaseThatIsNotStoredOrATableThatIsNotItsOwn) {
  json document = R"({"name": "models", "case": {"model": {"engine": "level2",
      "database": 9}}})"_json;
  EXPECT_TRUE(refused_at(document, "case.model.database", "9 is not a stored database"));
  document["case"]["model"]["database"] = 3;
  EXPECT_EQ(expand_study(document, stored_tables).runs.size(), 1u);
  EXPECT_TRUE(refused_at(document, "case.model.database")) << "no store to look in";
  document["case"]["model"]["table"] = table_json(0.005);
  try {
    expand_study(document, stored_tables);
    ADD_FAILURE() << "a table other than database 3's was accepted";
  } catch (const StudyError& e) {
    EXPECT_EQ(e.problems()[0].path, "case.model.table") << e.what();
  }
  document["case"]["model"].erase("database");
  EXPECT_EQ(expand_study(document).runs[0].case_json["model"]["table"], table_json(0.005))
      << "a table given without a database runs as given";
}

// Run 5 is a stored run of the tiny grid with a steady solution; the others have none. Counts
// the look-ups.
struct StoredRuns {
  int lookups = 0;
  StoredSteady operator()(int id) {
    ++lookups;
    if (id != 5) throw std::invalid_argument("run " + std::to_string(id) + " is not a stored run");
    json grid = to_json(CaseSpec{})["grid"];
    grid["preset"] = "tiny";
    return {"/data/runs/5/steady.h5", std::string(64, 'a'), grid};
  }
};

TEST(StudyExpander, ResolvesAStoredRunToStartFromIntoItsFileAndChecksum) {
  const json document = R"({"name": "from 5", "case": {"grid": {"preset": "tiny"},
      "steady": {"restart_from": {"run": 5}}},
      "method": {"type": "list", "variables": [{"path": "numerics.dissipation.vis4"}],
                 "list_of_points": [[2.0], [1.75]]}})"_json;
  StoredRuns runs;
  const Study study = expand_study(document, {}, std::ref(runs));
  ASSERT_EQ(study.runs.size(), 2u);
  for (const ExpandedRun& run : study.runs) {
    EXPECT_EQ(run.case_json["steady"]["restart"], "/data/runs/5/steady.h5");
    EXPECT_EQ(run.case_json["steady"]["restart_from"],
              json({{"run", 5}, {"sha256", std::string(64, 'a')}}));
  }
  EXPECT_EQ(runs.lookups, 1) << "the stored run is looked up once for the study";
  json plain = document;
  plain["case"]["steady"].erase("restart_from");
  EXPECT_NE(expand_study(plain).runs[0].fingerprint, study.runs[0].fingerprint);

  json pinned = document;
  pinned["case"]["steady"]["restart_from"]["sha256"] = std::string(64, 'a');
  EXPECT_EQ(expand_study(pinned, {}, StoredRuns()).runs.size(), 2u) << "its own checksum";
}

TEST(StudyExpander, RefusesARunToStartFromThatCannotBeUsedNamingTheKey) {
  json document = R"({"name": "from", "case": {"grid": {"preset": "tiny"},
      "steady": {"restart_from": {"run": 9}}}})"_json;
  EXPECT_TRUE(
      refused_at(document, "case.steady.restart_from", "run 9 is not a stored run", StoredRuns()));
  EXPECT_TRUE(refused_at(with(document, "/case/steady/restart_from/run", 5),
                         "case.steady.restart_from",
                         "there are no stored runs here"));
  document["case"]["steady"]["restart_from"]["run"] = 5;
  EXPECT_TRUE(refused_at(with(document, "/case/grid/preset", "coarse"),
                         "case.steady.restart_from",
                         "run 5 is on another grid",
                         StoredRuns()));
  EXPECT_TRUE(refused_at(with(document, "/case/steady/restart", "/etc/passwd"),
                         "case.steady.restart",
                         "give steady.restart_from or steady.restart, not both",
                         StoredRuns()));
  EXPECT_TRUE(refused_at(with(document, "/case/steady/restart_from/sha256", std::string(64, 'b')),
                         "case.steady.restart_from.sha256",
                         "is not that of run 5's steady solution",
                         StoredRuns()));
  EXPECT_TRUE(refused_at(with(document, "/case/steady/restart_from/run", "5"),
                         "case.steady.restart_from.run",
                         "expected an integer",
                         StoredRuns()));
  EXPECT_TRUE(refused_at(with(document, "/case/steady/restart_from/path", "/etc"),
                         "case.steady.restart_from.path",
                         "unknown key",
                         StoredRuns()));
  EXPECT_TRUE(refused_at(with(document, "/case/steady/restart_from", 5),
                         "case.steady.restart_from",
                         "expected an object",
                         StoredRuns()));
  json level2 = with(document, "/case/model", {{"engine", "level2"}, {"table", table_json(0.0)}});
  EXPECT_TRUE(refused_at(
      level2, "case.steady.restart_from", "a level2 run has no steady start", StoredRuns()));
  EXPECT_TRUE(problems_of(document, StoredRuns()).empty())
      << listed(problems_of(document, StoredRuns()));
}

TEST(StudyExpander, CountsADatabaseRunInItems) {
  const json document = R"({"name": "db", "case": {"grid": {"preset": "tiny"},
      "model": {"engine": "database"},
      "database": {"phi_min_deg": -10, "phi_max_deg": 10, "phi_step_deg": 10,
                   "delta_deg": [0, 5]}}})"_json;
  const Study study = expand_study(document);
  EXPECT_EQ(study.runs[0].engine, "database");
  EXPECT_EQ(study.runs[0].steps_total, 3 * 2 * 2 + 1) << "points of both sweeps, then damping";
}

TEST(StudyExpander, ListRunsItsPointsInOrder) {
  json document = with_method(kVis4List);
  document["description"] = "vis4 2.00 and 1.75";
  const Study study = expand_study(document);
  EXPECT_EQ(study.description, "vis4 2.00 and 1.75");
  EXPECT_EQ(study.method, "list");
  EXPECT_EQ(study.variables, std::vector<std::string>{"numerics.dissipation.vis4"});
  ASSERT_EQ(study.runs.size(), 2u);
  for (int n = 0; n < 2; ++n) EXPECT_EQ(study.runs[n].index, n);
  EXPECT_EQ(study.runs[0].parameters, R"({"numerics.dissipation.vis4": 2.0})"_json);
  EXPECT_EQ(study.runs[1].parameters, R"({"numerics.dissipation.vis4": 1.75})"_json);
  EXPECT_EQ(values_at(study, "numerics.dissipation.vis4"), (std::vector<json>{2.0, 1.75}));
  // The rest of each case is the resolved base case.
  json expected = to_json(CaseSpec{});
  expected["numerics"]["dissipation"]["vis4"] = 1.75;
  EXPECT_EQ(study.runs[1].case_json, expected);
}

TEST(StudyExpander, ListTakesDiscreteValuesByValue) {
  const json method = R"({
    "type": "list",
    "variables": [{"path": "numerics.scheme", "values": ["jst", "roe-muscl"]},
                  {"path": "numerics.dissipation.vis4"}],
    "list_of_points": [["roe-muscl", 2.0], ["jst", 1.75]]
  })"_json;
  const Study study = expand_study(with_method(method));
  EXPECT_EQ(values_at(study, "numerics.scheme"), (std::vector<json>{"roe-muscl", "jst"}));
  EXPECT_EQ(values_at(study, "numerics.dissipation.vis4"), (std::vector<json>{2.0, 1.75}));
  EXPECT_TRUE(refused_at(with_method(with(method, "/list_of_points/1/0", "roe")),
                         "method.list_of_points[1][0]",
                         "\"roe\" is not one of method.variables[0].values"));
}

TEST(StudyExpander, MultidimVariesTheFirstVariableFastest) {
  const Study study = expand_study(with_method(R"({
    "type": "multidim",
    "variables": [{"path": "numerics.dissipation.vis4", "lower_bound": 1.5, "upper_bound": 2.0},
                  {"path": "schedule.bump_amplitude", "lower_bound": 3, "upper_bound": 3.5}],
    "partitions": [2, 1]
  })"_json));
  EXPECT_EQ(study.method, "multidim");
  ASSERT_EQ(study.runs.size(), 6u);
  EXPECT_EQ(values_at(study, "numerics.dissipation.vis4"),
            (std::vector<json>{1.5, 1.75, 2.0, 1.5, 1.75, 2.0}));
  EXPECT_EQ(values_at(study, "schedule.bump_amplitude"),
            (std::vector<json>{3.0, 3.0, 3.0, 3.5, 3.5, 3.5}));
  EXPECT_EQ(study.runs[4].parameters,
            R"({"numerics.dissipation.vis4": 1.75, "schedule.bump_amplitude": 3.5})"_json);
  EXPECT_TRUE(study.runs[0].parameters["schedule.bump_amplitude"].is_number_float())
      << "a double field's values are doubles, however the bound was written";
}

TEST(StudyExpander, MultidimStepsDiscreteVariablesByIndex) {
  const json method = R"({
    "type": "multidim",
    "variables": [{"path": "numerics.multigrid.cycle", "values": ["V", "W"]},
                  {"path": "schedule.bump_amplitude", "values": [2.0, 2.5, 3.0, 3.5, 4.0]}],
    "partitions": [1, 2]
  })"_json;
  const Study study = expand_study(with_method(method));
  EXPECT_EQ(values_at(study, "numerics.multigrid.cycle"),
            (std::vector<json>{"V", "W", "V", "W", "V", "W"}));
  EXPECT_EQ(values_at(study, "schedule.bump_amplitude"),
            (std::vector<json>{2.0, 2.0, 3.0, 3.0, 4.0, 4.0}));
  // No partitions: the first value only.
  EXPECT_EQ(values_at(expand_study(with_method(with(method, "/partitions", {0, 0}))),
                      "schedule.bump_amplitude"),
            (std::vector<json>{2.0}));
  EXPECT_TRUE(refused_at(with_method(with(method, "/partitions/1", 3)),
                         "method.partitions[1]",
                         "3 partitions do not divide the 5 values"));
  EXPECT_TRUE(refused_at(with_method(with(method, "/partitions/0", 2)), "method.partitions[0]"));
}

TEST(StudyExpander, MultidimKeepsIntegerFieldsIntegral) {
  const json method = R"({
    "type": "multidim",
    "variables": [{"path": "numerics.multigrid.levels", "lower_bound": 1, "upper_bound": 3}],
    "partitions": [2]
  })"_json;
  const Study study = expand_study(with_method(method));
  EXPECT_EQ(values_at(study, "numerics.multigrid.levels"), (std::vector<json>{1, 2, 3}));
  for (const ExpandedRun& run : study.runs) {
    EXPECT_TRUE(run.parameters["numerics.multigrid.levels"].is_number_integer());
  }
  EXPECT_TRUE(refused_at(with_method(with(method, "/partitions/0", 4)),
                         "method.partitions[0]",
                         "4 partitions do not divide 1 to 3 evenly"));
  EXPECT_TRUE(refused_at(with_method(with(method, "/variables/0/lower_bound", 1.5)),
                         "method.variables[0].lower_bound",
                         "numerics.multigrid.levels is an integer: expected an integer, got 1.5"));
}

TEST(StudyExpander, MultidimValuesOutOfRangeNameTheirSource) {
  const json method = R"({
    "type": "multidim",
    "variables": [{"path": "numerics.smoothing", "lower_bound": -1.0, "upper_bound": 1.0}],
    "partitions": [2]
  })"_json;
  EXPECT_EQ(expand_study(with_method(method)).runs.size(), 3u) << "-1, 0 and 1 are valid";
  // -0.5 lies between the bounds and is refused: the partitions made it.
  EXPECT_TRUE(refused_at(with_method(with(method, "/partitions/0", 4)),
                         "method.partitions[0]",
                         "numerics.smoothing: -0.5 is neither"));
  EXPECT_TRUE(refused_at(with_method(with(method, "/variables/0/upper_bound", 11.0)),
                         "method.variables[0].upper_bound",
                         "numerics.smoothing: 11 is neither"));
  EXPECT_TRUE(refused_at(with_method(with(method, "/variables/0/upper_bound", -2.0)),
                         "method.variables[0].upper_bound",
                         "-2.0 is below lower_bound -1.0"));
}

// Dakota's centered_loop: the centre, then per variable -n ... -1, +1 ... +n steps.
TEST(StudyExpander, CenteredIsTheCentreThenEachVariableOutwards) {
  const Study study = expand_study(with_method(R"({
    "type": "centered",
    "variables": [{"path": "numerics.dissipation.vis4", "initial_point": 2.0},
                  {"path": "schedule.bump_amplitude", "initial_point": 3.0}],
    "step_vector": [0.25, 0.5],
    "steps_per_variable": [2, 1]
  })"_json));
  EXPECT_EQ(study.method, "centered");
  ASSERT_EQ(study.runs.size(), 1u + 2u * (2u + 1u));
  EXPECT_EQ(values_at(study, "numerics.dissipation.vis4"),
            (std::vector<json>{2.0, 1.5, 1.75, 2.25, 2.5, 2.0, 2.0}));
  EXPECT_EQ(values_at(study, "schedule.bump_amplitude"),
            (std::vector<json>{3.0, 3.0, 3.0, 3.0, 3.0, 2.5, 3.5}));
}

TEST(StudyExpander, CenteredStepsDiscreteVariablesByIndex) {
  const json method = R"({
    "type": "centered",
    "variables": [{"path": "numerics.multigrid.levels", "values": [1, 2, 3, 4, 5],
                   "initial_point": 3}],
    "step_vector": [2],
    "steps_per_variable": [1]
  })"_json;
  EXPECT_EQ(values_at(expand_study(with_method(method)), "numerics.multigrid.levels"),
            (std::vector<json>{3, 1, 5}));
  EXPECT_TRUE(refused_at(with_method(with(method, "/steps_per_variable/0", 2)),
                         "method.steps_per_variable[0]",
                         "2 steps of 2 from index 2 leave the 5 values"));
  EXPECT_TRUE(refused_at(with_method(with(method, "/step_vector/0", 0.5)),
                         "method.step_vector[0]",
                         "expected an integer index step"));
  EXPECT_TRUE(refused_at(with_method(with(method, "/variables/0/initial_point", 6)),
                         "method.variables[0].initial_point",
                         "6 is not one of method.variables[0].values"));
}

TEST(StudyExpander, VectorRunsFromTheInitialToTheFinalPoint) {
  const json method = R"({
    "type": "vector",
    "variables": [{"path": "numerics.dissipation.vis4", "initial_point": 2.0},
                  {"path": "schedule.bump_amplitude", "initial_point": 3.0}],
    "final_point": [1.7, 3.6],
    "num_steps": 3
  })"_json;
  const Study study = expand_study(with_method(method));
  EXPECT_EQ(study.method, "vector");
  ASSERT_EQ(study.runs.size(), 4u);
  const std::vector<json> vis4 = values_at(study, "numerics.dissipation.vis4");
  const std::vector<json> bump = values_at(study, "schedule.bump_amplitude");
  // Both ends exactly as written, however the steps round.
  EXPECT_EQ(vis4.front(), 2.0);
  EXPECT_EQ(vis4.back(), 1.7);
  EXPECT_EQ(bump.front(), 3.0);
  EXPECT_EQ(bump.back(), 3.6);
  EXPECT_NEAR(vis4[1].get<double>(), 1.9, 1e-15);
  EXPECT_NEAR(bump[2].get<double>(), 3.4, 1e-15);
  EXPECT_EQ(expand_study(with_method(with(method, "/num_steps", 0))).runs.size(), 1u);
}

TEST(StudyExpander, VectorStepsDiscreteVariablesByIndex) {
  const json method = R"({
    "type": "vector",
    "variables": [{"path": "numerics.multigrid.cycle", "values": ["V", "W"], "initial_point": "W"},
                  {"path": "numerics.multigrid.levels", "initial_point": 1}],
    "final_point": ["V", 5],
    "num_steps": 1
  })"_json;
  const Study study = expand_study(with_method(method));
  EXPECT_EQ(values_at(study, "numerics.multigrid.cycle"), (std::vector<json>{"W", "V"}));
  EXPECT_EQ(values_at(study, "numerics.multigrid.levels"), (std::vector<json>{1, 5}));
  EXPECT_TRUE(refused_at(with_method(with(method, "/num_steps", 2)),
                         "method.final_point[0]",
                         "2 steps do not divide the -1 index steps"));
  // An integer field steps in integers: 1 to 5 in 2 steps, not in 3.
  const json levels = with(with(method, "/num_steps", 2), "/final_point/0", "W");
  const Study three = expand_study(with_method(levels));
  EXPECT_EQ(values_at(three, "numerics.multigrid.levels"), (std::vector<json>{1, 3, 5}));
  EXPECT_EQ(values_at(three, "numerics.multigrid.cycle"), (std::vector<json>{"W", "W", "W"}));
  EXPECT_TRUE(refused_at(with_method(with(levels, "/num_steps", 3)),
                         "method.final_point[1]",
                         "3 steps do not divide 1 to 5 evenly"));
}

TEST(StudyExpander, SpecHashIsTheCanonicalDocument) {
  const json document = with_method(kVis4List);
  const Study study = expand_study(document);
  EXPECT_EQ(study.spec_hash.size(), 64u);
  EXPECT_EQ(study.spec_hash.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_EQ(study.spec_hash, io::sha256_hex(document.dump()));
  EXPECT_EQ(expand_study(document).spec_hash, study.spec_hash);
  // Whitespace and key order are not part of the document.
  const std::string reordered = R"({ "method": {"list_of_points": [[2.0], [1.75]],
      "variables": [{"path": "numerics.dissipation.vis4"}], "type": "list"},
      "case": {}, "name": "test" })";
  EXPECT_EQ(expand_study_text(reordered).spec_hash, study.spec_hash);
  EXPECT_NE(expand_study(with(document, "/description", "x")).spec_hash, study.spec_hash);
  EXPECT_NE(expand_study(with(document, "/method/list_of_points/1/0", 1.5)).spec_hash,
            study.spec_hash);
}

TEST(StudyExpander, FingerprintsIdentifyTheResolvedCase) {
  const Study study = expand_study(with_method(kVis4List));
  ASSERT_EQ(study.runs.size(), 2u);
  for (const ExpandedRun& run : study.runs) {
    EXPECT_EQ(run.fingerprint, case_fingerprint_sha256(run.case_json));
    EXPECT_EQ(run.fingerprint.size(), 64u);
    EXPECT_NE(run.fingerprint, io::sha256_hex(run.case_json.dump())) << "the model version too";
  }
  EXPECT_NE(study.runs[0].fingerprint, study.runs[1].fingerprint);
  // The same case, however the study says it: defaults written out or not, another study.
  const Study baseline = expand_study({{"name", "b"}, {"case", to_json(CaseSpec{})}});
  EXPECT_EQ(baseline.runs[0].fingerprint, study.runs[0].fingerprint);
  EXPECT_NE(baseline.spec_hash, study.spec_hash);
}

TEST(StudyExpander, RefusesUnknownKeysEverywhere) {
  json document = with_method(kVis4List);
  EXPECT_TRUE(refused_at(with(document, "/bogus", 1),
                         "bogus",
                         "unknown key (known: name, description, case, method)"));
  EXPECT_TRUE(refused_at(with(document, "/method/partitions", {1}),
                         "method.partitions",
                         "unknown key (known: type, variables, list_of_points)"));
  EXPECT_TRUE(refused_at(with(document, "/method/variables/0/lower_bound", 1.0),
                         "method.variables[0].lower_bound",
                         "unknown key (known: path, values)"));
  EXPECT_TRUE(refused_at(with(document, "/case/numerics/dissipation/vis5", 1.0),
                         "case.numerics.dissipation.vis5",
                         "unknown key (known: vis2, vis4)"));
}

TEST(StudyExpander, RefusesWrongTypes) {
  const json document = with_method(kVis4List);
  EXPECT_TRUE(refused_at(json::array(), "", "expected a study object, got []"));
  EXPECT_TRUE(refused_at(with(document, "/name", 7), "name", "expected a non-empty string"));
  EXPECT_TRUE(refused_at(with(document, "/name", ""), "name", "expected a non-empty string"));
  EXPECT_TRUE(refused_at(with(document, "/description", 1), "description", "expected a string"));
  EXPECT_TRUE(refused_at(with(document, "/case", 3), "case", "expected an object, got 3"));
  EXPECT_TRUE(refused_at(with(document, "/method", "list"), "method", "expected an object"));
  EXPECT_TRUE(refused_at(with(document, "/method/type", 1), "method.type", "expected a string"));
  EXPECT_TRUE(refused_at(with(document, "/method/variables", json::object()),
                         "method.variables",
                         "expected an array"));
  EXPECT_TRUE(
      refused_at(with(document, "/method/variables/0", "vis4"), "method.variables[0]", "expected"));
  EXPECT_TRUE(refused_at(
      with(document, "/method/variables/0/path", 4), "method.variables[0].path", "expected"));
  EXPECT_TRUE(refused_at(
      with(document, "/method/list_of_points", 2.0), "method.list_of_points", "expected an array"));
  EXPECT_TRUE(refused_at(with(document, "/method/list_of_points/1", 1.75),
                         "method.list_of_points[1]",
                         "expected an array of 1 values (one per variable), got 1.75"));
  EXPECT_TRUE(refused_at(with(document, "/method/variables/0/values", "jst"),
                         "method.variables[0].values",
                         "expected a non-empty array"));
  EXPECT_TRUE(refused_at(with(document, "/method/variables/0/values", {2.0, 1.75, 2}),
                         "method.variables[0].values[2]",
                         "2 repeats method.variables[0].values[0]"));
}

TEST(StudyExpander, RefusesMissingRequiredKeys) {
  const json document = with_method(kVis4List);
  EXPECT_TRUE(refused_at(without(document, "/name"), "name", "required key is missing"));
  EXPECT_TRUE(refused_at(without(document, "/case"), "case", "required key is missing"));
  EXPECT_TRUE(refused_at(without(document, "/method/type"), "method.type", "required"));
  EXPECT_TRUE(refused_at(without(document, "/method/variables/0/path"),
                         "method.variables[0].path",
                         "required key is missing"));
  EXPECT_TRUE(refused_at(with(document, "/method/type", "grid"),
                         "method.type",
                         "'grid' is not one of list, multidim, centered, vector"));
  EXPECT_TRUE(refused_at(with(document, "/case/model", {{"engine", "level9"}}),
                         "case.model.engine",
                         "'level9' is not one of level3, level2, level2-hysteresis, database"));
  const json multidim = with_method(
      R"({"type": "multidim", "variables": [{"path": "flow.mach"}], "partitions": [1]})"_json);
  EXPECT_TRUE(refused_at(multidim, "method.variables[0].lower_bound", "required key is missing"));
  EXPECT_TRUE(refused_at(multidim, "method.variables[0].upper_bound", "required key is missing"));
  EXPECT_TRUE(refused_at(with(with(multidim, "/method/variables/0/values", {0.3, 0.5}),
                              "/method/variables/0/lower_bound",
                              0.3),
                         "method.variables[0]",
                         "has both values and bounds"));
}

TEST(StudyExpander, RefusesBaseCasesTheCaseParserRefuses) {
  const json document = with_method(kVis4List);
  EXPECT_TRUE(refused_at(with(document, "/case/numerics", {{"dissipation", {{"vis4", -1}}}}),
                         "case.numerics.dissipation.vis4",
                         "-1"));
  EXPECT_TRUE(refused_at(with(document, "/case/numerics", {{"multigrid", {{"levels", 2.5}}}}),
                         "case.numerics.multigrid.levels",
                         "expected an integer, got 2.5"));
}

TEST(StudyExpander, RefusesVariablePathsNotInTheCase) {
  json document = with_method(kVis4List);
  EXPECT_TRUE(refused_at(with(document, "/method/variables/0/path", "numerics.dissipation.vis5"),
                         "method.variables[0].path",
                         "numerics.dissipation.vis5: unknown key 'vis5'"));
  EXPECT_TRUE(refused_at(with(document, "/method/variables/0/path", ""),
                         "method.variables[0].path",
                         "expected a dotted path into the case"));
  // Checked against the resolved case's keys even when the base case is refused too.
  document["case"] = {{"flow", {{"mach", 2.0}}}};
  document["method"]["variables"][0]["path"] = "flow.mch";
  EXPECT_TRUE(refused_at(document, "case.flow.mach"));
  EXPECT_TRUE(refused_at(document, "method.variables[0].path", "flow.mch: unknown key 'mch'"));
}

TEST(StudyExpander, RefusesRepeatedAndOverlappingVariables) {
  json method = kVis4List;
  method["variables"].push_back({{"path", "numerics.dissipation.vis4"}});
  method["list_of_points"] = {{2.0, 2.0}};
  EXPECT_TRUE(refused_at(with_method(method),
                         "method.variables[1].path",
                         "'numerics.dissipation.vis4' repeats method.variables[0].path"));
  method["variables"][1]["path"] = "numerics.dissipation";
  EXPECT_TRUE(refused_at(with_method(method),
                         "method.variables[1].path",
                         "'numerics.dissipation' overlaps method.variables[0].path"));
  method["variables"][1]["path"] = "numerics.dissipation.vis2";
  EXPECT_EQ(expand_study(with_method(method)).runs.size(), 1u) << "a sibling is no overlap";
}

TEST(StudyExpander, RefusedValuesNameTheirStudyPathAndTheCaseParsersMessage) {
  json method = kVis4List;
  method["list_of_points"] = {{2.0}, {-1}};
  const std::vector<FieldProblem> problems = problems_of(with_method(method));
  ASSERT_EQ(problems.size(), 1u) << listed(problems);
  EXPECT_EQ(problems[0].path, "method.list_of_points[1][0]");
  // The case parser's message whole, as the case parser words it.
  const std::string parser = [] {
    try {
      parse_case({{"numerics", {{"dissipation", {{"vis4", -1}}}}}});
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  }();
  EXPECT_TRUE(parser.starts_with("numerics.dissipation.vis4: -1")) << parser;
  EXPECT_EQ(problems[0].detail, parser);

  json levels = R"({"type": "list", "variables": [{"path": "numerics.multigrid.levels"}],
                    "list_of_points": [[2.5]]})"_json;
  EXPECT_TRUE(refused_at(with_method(levels),
                         "method.list_of_points[0][0]",
                         "numerics.multigrid.levels: expected an integer, got 2.5"));
  // The parser names another key than the variable's: the value that made the case invalid.
  json preset = R"({"type": "list", "variables": [{"path": "schedule.preset"}],
                    "list_of_points": [["paper"], ["custom"]]})"_json;
  EXPECT_TRUE(
      refused_at(with_method(preset), "method.list_of_points[1][0]", "schedule.segments: "));
}

TEST(StudyExpander, RefusesNegativeCountsAndMismatchedLengths) {
  const json multidim = with_method(R"({"type": "multidim",
      "variables": [{"path": "flow.mach", "lower_bound": 0.3, "upper_bound": 0.5}],
      "partitions": [1]})"_json);
  EXPECT_TRUE(refused_at(
      with(multidim, "/method/partitions/0", -1), "method.partitions[0]", "-1 is below 0"));
  EXPECT_TRUE(refused_at(
      with(multidim, "/method/partitions/0", 1.5), "method.partitions[0]", "expected an integer"));
  EXPECT_TRUE(refused_at(with(multidim, "/method/partitions", {1, 1}),
                         "method.partitions",
                         "expected an array of 1 elements (one per variable), got [1,1]"));

  const json centered = with_method(R"({"type": "centered",
      "variables": [{"path": "flow.mach", "initial_point": 0.4}],
      "step_vector": [0.05], "steps_per_variable": [1]})"_json);
  EXPECT_EQ(expand_study(centered).runs.size(), 3u);
  EXPECT_TRUE(refused_at(with(centered, "/method/steps_per_variable/0", -2),
                         "method.steps_per_variable[0]",
                         "-2 is below 0"));
  EXPECT_TRUE(refused_at(
      with(centered, "/method/step_vector", json::array()), "method.step_vector", "expected"));
  EXPECT_TRUE(refused_at(without(centered, "/method/variables/0/initial_point"),
                         "method.variables[0].initial_point",
                         "required key is missing"));

  const json vector = with_method(R"({"type": "vector",
      "variables": [{"path": "flow.mach", "initial_point": 0.4}],
      "final_point": [0.5], "num_steps": 1})"_json);
  EXPECT_TRUE(refused_at(with(vector, "/method/num_steps", -1), "method.num_steps", "-1 is below"));
  EXPECT_TRUE(refused_at(
      with(vector, "/method/final_point", {0.5, 0.6}), "method.final_point", "expected"));
  EXPECT_TRUE(refused_at(with(vector, "/method/final_point/0", "fast"),
                         "method.final_point[0]",
                         "expected a number, got \"fast\""));
  // A continuous variable must hold a number in the case to be stepped.
  EXPECT_TRUE(refused_at(with(vector, "/method/variables/0/path", "numerics.scheme"),
                         "method.variables[0]",
                         "numerics.scheme holds \"jst\", not a number"));
}

TEST(StudyExpander, RefusesEmptyDesigns) {
  json document = with_method(kVis4List);
  EXPECT_TRUE(refused_at(with(document, "/method/list_of_points", json::array()),
                         "method.list_of_points",
                         "no points"));
  document["method"]["variables"] = json::array();
  document["method"]["list_of_points"] = {json::array()};
  EXPECT_TRUE(refused_at(document, "method.variables", "no variables"));
}

TEST(StudyExpander, RefusesMoreRunsThanTheLimit) {
  const std::string limit = "the design has more than " + std::to_string(kMaxStudyRuns) + " runs";
  const json multidim = with_method(R"({"type": "multidim",
      "variables": [{"path": "flow.mach", "lower_bound": 0.3, "upper_bound": 0.5},
                    {"path": "flow.alpha_deg", "lower_bound": 10, "upper_bound": 20}],
      "partitions": [40, 40]})"_json);
  EXPECT_TRUE(refused_at(multidim, "method.partitions", limit));
  EXPECT_TRUE(refused_at(with(multidim, "/method/partitions", {18446744073709551615u, 1}),
                         "method.partitions",
                         limit));
  EXPECT_EQ(expand_study(with(multidim, "/method/partitions", {9, 9})).runs.size(), 100u);

  const json vector = with_method(R"({"type": "vector",
      "variables": [{"path": "flow.mach", "initial_point": 0.1}],
      "final_point": [0.9], "num_steps": 1000})"_json);
  EXPECT_TRUE(refused_at(vector, "method.num_steps", limit));
  EXPECT_EQ(expand_study(with(vector, "/method/num_steps", kMaxStudyRuns - 1)).runs.size(),
            static_cast<std::size_t>(kMaxStudyRuns));

  const json centered = with_method(R"({"type": "centered",
      "variables": [{"path": "time.tau_end", "initial_point": 400}],
      "step_vector": [1], "steps_per_variable": [500]})"_json);
  EXPECT_TRUE(refused_at(centered, "method.steps_per_variable", limit));

  json list = with_method(kVis4List);
  list["method"]["list_of_points"] = json::array();
  for (int n = 0; n <= kMaxStudyRuns; ++n) list["method"]["list_of_points"].push_back({1.0 + n});
  EXPECT_TRUE(refused_at(list, "method.list_of_points", limit));
}

TEST(StudyExpander, RefusesRunningOneCaseTwice) {
  json document = with_method(kVis4List);
  document["method"]["list_of_points"] = {{2.0}, {1.75}, {2}};
  EXPECT_TRUE(refused_at(document, "method.list_of_points[2]", "run 2"));
  const json centered = with_method(R"({"type": "centered",
      "variables": [{"path": "flow.mach", "initial_point": 0.4}],
      "step_vector": [0.0], "steps_per_variable": [1]})"_json);
  EXPECT_TRUE(refused_at(centered, "method.step_vector[0]", "run 1"));
}

TEST(StudyExpander, CollectsEveryProblem) {
  json document = with_method(kVis4List);
  document["case"]["model"] = {{"engine", "level9"}};
  document["bogus"] = true;
  document["method"]["variables"][0]["path"] = "numerics.vis4";
  const std::vector<FieldProblem> problems = problems_of(document);
  EXPECT_EQ(problems.size(), 3u) << listed(problems);
  EXPECT_TRUE(refused_at(document, "case.model.engine"));
  EXPECT_TRUE(refused_at(document, "bogus"));
  EXPECT_TRUE(refused_at(document, "method.variables[0].path"));

  // Every refused point, each once.
  json points = with_method(kVis4List);
  points["method"]["list_of_points"] = {{-1.0}, {2.0}, {-2.0}, {-1.0}};
  const std::vector<FieldProblem> refused = problems_of(points);
  ASSERT_EQ(refused.size(), 3u) << listed(refused);
  EXPECT_EQ(refused[0].path, "method.list_of_points[0][0]");
  EXPECT_EQ(refused[1].path, "method.list_of_points[2][0]");
  EXPECT_EQ(refused[2].path, "method.list_of_points[3][0]");
}

TEST(StudyExpander, ReturnsNothingOfARefusedStudy) {
  Study study = expand_study(with_method(kVis4List));
  json document = with_method(kVis4List);
  document["method"]["list_of_points"] = {{1.5}, {1.25}, {-1.0}};  // the last point is refused
  try {
    study = expand_study(document);
    ADD_FAILURE() << "expanded a study with an invalid point";
  } catch (const StudyError& e) {
    ASSERT_EQ(e.problems().size(), 1u) << listed(e.problems());
    EXPECT_EQ(e.problems()[0].path, "method.list_of_points[2][0]");
    EXPECT_TRUE(std::string(e.what()).starts_with(
        "method.list_of_points[2][0]: numerics.dissipation.vis4: -1"))
        << e.what();
  }
  ASSERT_EQ(study.runs.size(), 2u);
  EXPECT_EQ(study.runs[1].parameters["numerics.dissipation.vis4"], 1.75);
}

TEST(StudyExpander, TextThatIsNotJsonIsOneProblemAtTheRoot) {
  try {
    expand_study_text("{\"name\": ");
    ADD_FAILURE() << "expanded text that is not JSON";
  } catch (const StudyError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].path, "");
    EXPECT_TRUE(e.problems()[0].detail.starts_with("not valid JSON: ")) << e.problems()[0].detail;
    EXPECT_TRUE(std::string(e.what()).starts_with("study: not valid JSON: ")) << e.what();
  }
  EXPECT_EQ(expand_study_text(with_method(kVis4List).dump()).runs.size(), 2u);
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

Study study_file(std::string_view stem) {
  return expand_study_text(read_text(std::filesystem::path(ROLLSIM_SOURCE_DIR) / "studies" /
                                     (std::string(stem) + ".json")));
}

TEST(StudyFiles, EveryStudyFileExpands) {
  const std::filesystem::path dir = std::filesystem::path(ROLLSIM_SOURCE_DIR) / "studies";
  std::set<std::string> stems;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().string());
    const std::string stem = entry.path().stem().string();
    stems.insert(stem);
    try {
      const Study study = expand_study_text(read_text(entry.path()));
      EXPECT_EQ(study.name, stem);
      EXPECT_FALSE(study.description.empty());
      EXPECT_EQ(study.engine,
                stem.starts_with("database")           ? "database"
                : stem.starts_with("model-comparison") ? "level3, level2, level2-hysteresis"
                                                       : "level3");
      EXPECT_FALSE(study.runs.empty());
      const std::string preset = stem.ends_with("-coarse") ? "coarse"
                                 : stem == "demo"          ? "medium"
                                                           : "paper";
      for (const ExpandedRun& run : study.runs) {
        EXPECT_EQ(run.case_json["grid"]["preset"], preset);
        EXPECT_EQ(run.case_json["schedule"]["preset"], "paper");
      }
    } catch (const StudyError& e) {
      ADD_FAILURE() << listed(e.problems());
    }
  }
  const std::set<std::string> expected = {"paper-baseline",
                                          "paper-baseline-coarse",
                                          "vis4-sensitivity",
                                          "vis4-sensitivity-coarse",
                                          "bump-sensitivity",
                                          "bump-sensitivity-coarse",
                                          "scheme-comparison",
                                          "scheme-comparison-coarse",
                                          "database-coarse",
                                          "model-comparison-coarse",
                                          "demo"};
  EXPECT_EQ(stems, expected);
}

TEST(StudyFiles, StudiesVaryWhatTheirNamesSay) {
  for (const std::string suffix : {"", "-coarse"}) {
    SCOPED_TRACE(suffix);
    const Study baseline = study_file("paper-baseline" + suffix);
    ASSERT_EQ(baseline.runs.size(), 1u);
    const Study vis4 = study_file("vis4-sensitivity" + suffix);
    EXPECT_EQ(values_at(vis4, "numerics.dissipation.vis4"), (std::vector<json>{2.0, 1.75}));
    const Study bump = study_file("bump-sensitivity" + suffix);
    EXPECT_EQ(values_at(bump, "schedule.bump_amplitude"), (std::vector<json>{3.0, 3.5}));
    const Study scheme = study_file("scheme-comparison" + suffix);
    EXPECT_EQ(values_at(scheme, "numerics.scheme"), (std::vector<json>{"jst", "roe-muscl"}));
    // Each study's first run is the baseline itself: the same case, the same fingerprint.
    for (const Study* study : {&vis4, &bump, &scheme}) {
      EXPECT_EQ(study->runs[0].fingerprint, baseline.runs[0].fingerprint) << study->name;
    }
  }
  // The baseline's case is the bundled paper case.
  const json paper = json::parse(
      read_text(std::filesystem::path(ROLLSIM_SOURCE_DIR) / "studies/cases/paper.json"));
  EXPECT_EQ(study_file("paper-baseline").runs[0].case_json, to_json(parse_case(paper)));
  const Study demo = study_file("demo");
  EXPECT_EQ(values_at(demo, "numerics.dissipation.vis4"), (std::vector<json>{2.0, 1.75}));
  // The model comparison's level-3 run is the coarse baseline; its table is the database's.
  const Study models = study_file("model-comparison-coarse");
  EXPECT_EQ(values_at(models, "model.engine"),
            (std::vector<json>{"level3", "level2", "level2-hysteresis"}));
  EXPECT_EQ(models.runs[0].fingerprint, study_file("paper-baseline-coarse").runs[0].fingerprint);
  const Study database = study_file("database-coarse");
  EXPECT_EQ(database.runs[0].steps_total, 17 * 3 * 2 + 1);
}

// study.schema.json against the reader. The reader's key and name lists are read from its own
// messages ("unknown key (known: ...)", "'x' is not one of ..."), which it builds from the lists
// it checks with; a schema key the reader lacks, or one it has and the schema does not, fails.
class StudySchema : public ::testing::Test {
 protected:
  void SetUp() override {
    schema_ = json::parse(
        read_text(std::filesystem::path(ROLLSIM_SOURCE_DIR) / "schema/study.schema.json"));
    EXPECT_EQ(schema_.at("$schema"), "https://json-schema.org/draft/2020-12/schema");
  }

  // A valid study of each method type, using only keys the schema requires.
  static json valid_study(const std::string& type) {
    json method;
    if (type == "list") {
      method = R"({"type": "list", "variables": [{"path": "flow.mach"}],
                   "list_of_points": [[0.4]]})"_json;
    } else if (type == "multidim") {
      method = R"({"type": "multidim",
                   "variables": [{"path": "flow.mach", "lower_bound": 0.3, "upper_bound": 0.5}],
                   "partitions": [1]})"_json;
    } else if (type == "centered") {
      method = R"({"type": "centered", "variables": [{"path": "flow.mach", "initial_point": 0.4}],
                   "step_vector": [0.1], "steps_per_variable": [1]})"_json;
    } else {
      method = R"({"type": "vector", "variables": [{"path": "flow.mach", "initial_point": 0.4}],
                   "final_point": [0.5], "num_steps": 1})"_json;
    }
    return with_method(method);
  }

  // The names listed after `marker` in the detail of the problem at `path`.
  static std::set<std::string> listed_names(const json& document,
                                            const std::string& path,
                                            const std::string& marker,
                                            const std::string& end) {
    for (const FieldProblem& p : problems_of(document)) {
      if (p.path != path) continue;
      const std::size_t start = p.detail.find(marker);
      if (start == std::string::npos) continue;
      std::string names = p.detail.substr(start + marker.size());
      names = names.substr(0, names.size() - end.size());
      std::set<std::string> out;
      std::size_t from = 0;
      while (from <= names.size()) {
        const std::size_t comma = names.find(", ", from);
        out.insert(names.substr(from, comma - from));
        if (comma == std::string::npos) break;
        from = comma + 2;
      }
      return out;
    }
    ADD_FAILURE() << "no problem at '" << path << "' listing names";
    return {};
  }

  // The keys the reader knows in the object at `pointer`, from its refusal of one more.
  static std::set<std::string> reader_keys(json document, const std::string& pointer) {
    const std::string key_pointer = pointer + "/no_such_key";
    document[json::json_pointer(key_pointer)] = 1;
    std::string
        path;  // the pointer as a study path: "/method/variables/0/x" is "method.variables[0].x"
    std::size_t from = 1;
    while (from <= key_pointer.size()) {
      const std::size_t slash = std::min(key_pointer.find('/', from), key_pointer.size());
      const std::string token = key_pointer.substr(from, slash - from);
      const bool index = token.find_first_not_of("0123456789") == std::string::npos;
      path += index ? "[" + token + "]" : (path.empty() ? "" : ".") + token;
      from = slash + 1;
    }
    return listed_names(document, path, "unknown key (known: ", ")");
  }

  static std::set<std::string> strings(const json& array) {
    std::set<std::string> out;
    for (const json& element : array) out.insert(element.get<std::string>());
    return out;
  }

  static std::set<std::string> schema_keys(const json& node) {
    std::set<std::string> out;
    for (const auto& item : node.at("properties").items()) out.insert(item.key());
    return out;
  }

  const json& resolve(const json& node) const {
    const std::string ref = node.at("$ref").get<std::string>();
    return schema_.at(json::json_pointer(ref.substr(1)));  // "#/$defs/..."
  }

  // The method definitions by their type's name.
  std::vector<std::pair<std::string, const json*>> methods() const {
    std::vector<std::pair<std::string, const json*>> out;
    for (const json& ref : schema_.at("properties").at("method").at("oneOf")) {
      const json& method = resolve(ref);
      out.emplace_back(method.at("properties").at("type").at("const").get<std::string>(), &method);
    }
    return out;
  }

  json schema_;
};

TEST_F(StudySchema, HasTheReadersTopLevelKeys) {
  const json document = valid_study("list");
  EXPECT_EQ(schema_.value("additionalProperties", json(true)), json(false));
  EXPECT_EQ(schema_keys(schema_), reader_keys(document, ""));
  EXPECT_EQ(schema_["properties"]["case"]["$ref"], "case.schema.json");
  for (const auto& [key, property] : schema_["properties"].items()) {
    EXPECT_TRUE(property.contains("description")) << key;
  }
  // Required keys are refused when missing; the others are not.
  const std::set<std::string> required = strings(schema_["required"]);
  for (const std::string& key : schema_keys(schema_)) {
    if (!document.contains(key)) continue;
    const json missing = without(document, "/" + key);
    if (required.contains(key)) {
      EXPECT_TRUE(refused_at(missing, key, "required key is missing")) << key;
    } else {
      EXPECT_TRUE(problems_of(missing).empty()) << key << listed(problems_of(missing));
    }
  }
  EXPECT_TRUE(required.contains("name") && required.contains("case"));
}

TEST_F(StudySchema, HasTheReadersMethodTypes) {
  std::set<std::string> schema_types;
  for (const auto& [type, method] : methods()) schema_types.insert(type);
  EXPECT_EQ(
      schema_types,
      listed_names(
          with(valid_study("list"), "/method/type", "grid"), "method.type", "is not one of ", ""));
}

TEST_F(StudySchema, HasTheReadersMethodAndVariableKeys) {
  for (const auto& [type, method] : methods()) {
    SCOPED_TRACE(type);
    const json document = valid_study(type);
    ASSERT_TRUE(problems_of(document).empty()) << listed(problems_of(document));
    EXPECT_EQ(method->value("additionalProperties", json(true)), json(false));
    EXPECT_EQ(schema_keys(*method), reader_keys(document, "/method"));
    for (const std::string& key : strings(method->at("required"))) {
      EXPECT_TRUE(refused_at(without(document, "/method/" + key),
                             key == "type" ? "method.type" : "method." + key,
                             "required key is missing"))
          << key;
    }
    const json& variable = resolve(method->at("properties").at("variables").at("items"));
    EXPECT_EQ(variable.value("additionalProperties", json(true)), json(false));
    EXPECT_EQ(schema_keys(variable), reader_keys(document, "/method/variables/0"));
    for (const std::string& key : strings(variable.at("required"))) {
      EXPECT_TRUE(refused_at(without(document, "/method/variables/0/" + key),
                             "method.variables[0]." + key,
                             "required key is missing"))
          << key;
    }
  }
}

TEST_F(StudySchema, HasTheReadersCounts) {
  const json& count = schema_.at("$defs").at("count");
  EXPECT_EQ(count.at("type"), "integer");
  EXPECT_EQ(count.at("minimum"), 0);
  const json documents[] = {with(valid_study("multidim"), "/method/partitions/0", -1),
                            with(valid_study("centered"), "/method/steps_per_variable/0", -1),
                            with(valid_study("vector"), "/method/num_steps", -1)};
  EXPECT_TRUE(refused_at(documents[0], "method.partitions[0]", "-1 is below 0"));
  EXPECT_TRUE(refused_at(documents[1], "method.steps_per_variable[0]", "-1 is below 0"));
  EXPECT_TRUE(refused_at(documents[2], "method.num_steps", "-1 is below 0"));
  const json& list = resolve(schema_["properties"]["method"]["oneOf"][0]);
  EXPECT_EQ(list.at("properties").at("list_of_points").at("maxItems"), kMaxStudyRuns);
}

}  // namespace
}  // namespace rollsim::server
