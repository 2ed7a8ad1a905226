// SPDX-License-Identifier: MIT
// The case: defaults, validation, the JSON reader and writer, and case.schema.json kept in step.
#include "case/case.hpp"

#include <gtest/gtest.h>

#include <cfenv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "case/case_json.hpp"

namespace rollsim {
namespace {

using nlohmann::json;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The message of the std::invalid_argument that f throws, or "" if it throws none.
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

std::string parse_error(const json& j) {
  return error_of([&] { parse_case(j); });
}

::testing::AssertionResult starts_with(const std::string& text, std::string_view prefix) {
  if (text.starts_with(prefix)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not start with '" << prefix << "'";
}

json with(json j, const std::string& pointer, json value) {
  j[json::json_pointer(pointer)] = std::move(value);
  return j;
}

// A valid custom schedule of one segment, so segment keys can be varied one at a time.
CaseSpec custom_case() {
  CaseSpec spec;
  spec.schedule.preset = "custom";
  spec.schedule.segments = {ScheduleSegment{SegmentKind::kHold, 0.0, 400.0, 0.0, 0.0, 0.0}};
  return spec;
}

// A level-2 case: the memoryless model on a three-point table.
CaseSpec level2_case() {
  CaseSpec spec;
  spec.model.engine = EngineKind::kLevel2;
  spec.model.table = dynamics::AeroTable{17.0,
                                         0.5,
                                         {-10.0, 0.0, 10.0},
                                         {{0.01, 0.0, -0.01}, {0.05, 0.06, 0.05}},
                                         {{0.02, 0.0, -0.02}, {0.05, 0.06, 0.05}},
                                         -0.2};
  return spec;
}

TEST(Case, DefaultsAreTheTestcase) {
  const CaseSpec c;
  EXPECT_EQ(c.grid.preset, "paper");
  EXPECT_FALSE(c.grid.dims);
  EXPECT_EQ(c.flow.mach, 0.5);
  EXPECT_EQ(c.flow.alpha_deg, 17.0);
  EXPECT_EQ(c.flow.gamma, 1.4);
  EXPECT_EQ(c.numerics.scheme, SchemeKind::kJst);
  EXPECT_EQ(c.numerics.dissipation.vis2, 0.5);
  EXPECT_EQ(c.numerics.dissipation.vis4, 2.0);
  EXPECT_EQ(c.motion.inertia, 0.37340);
  EXPECT_EQ(c.motion.rho_inf, 1.21);
  EXPECT_EQ(c.motion.s_ref, 0.46);
  EXPECT_EQ(c.motion.l_ref, 1.0);
  // testcase.md 3: K = rho_inf S_ref l_ref^3 / (2 I_phi) = 0.74531.
  const MotionSettings& m = c.motion;
  EXPECT_NEAR(m.rho_inf * m.s_ref * std::pow(m.l_ref, 3) / (2.0 * m.inertia), 0.74531, 5e-6);
  EXPECT_EQ(c.schedule.preset, "paper");
  EXPECT_EQ(c.schedule.bump_amplitude, 3.0);
  EXPECT_EQ(c.time.tau_end, 400.0);
  EXPECT_NO_THROW(validate(c));
  EXPECT_EQ(parse_case_text("{}"), c);
}

// Every field away from its default, with doubles that have no short decimal form.
CaseSpec everything_changed() {
  CaseSpec c;
  c.name = "vis4 = 1.75, \"quoted\"";
  c.grid = {"medium", std::array{21, 33, 13}, 9.5, 7.25};
  c.flow = {0.1 + 0.2, -3.0 / 7.0, 1.3};
  c.numerics.scheme = SchemeKind::kRoeMuscl;
  c.numerics.dissipation = {0.25, 1.75};
  c.numerics.upwind = {0.05, -1.0 / 3.0, 1e-300};
  c.numerics.matrix = {0.3, 0.05};
  c.numerics.cfl = 2.5;
  c.numerics.smoothing = 0.7;
  c.numerics.smoother = SmootherKind::kLuSgs;
  c.numerics.lu_sgs = {12.5, 1.0 + 1.0 / 3.0};
  c.numerics.multigrid = {4, CycleKind::kV, 2, 1, 1.0 / 7.0};
  c.steady = {5.5,
              -2.5,
              12,
              8.5,
              DropFromKind::kFreeStream,
              "start.h5",
              StoredRestart{3, std::string(64, 'c')}};
  c.time = {0.1,
            10.3,
            7,
            3.0,
            2e-7,
            InnerStartKind::kExtrapolated,
            4,
            MultigridSettings{2, CycleKind::kV, 3, 0, 0.25}};
  c.motion = {CouplingKind::kPrescribed, 1.0, 0.01, 0.4, 1.2, 0.5, 1.1, 5.0, 0.25};
  c.schedule.preset = "custom";
  c.schedule.bump_amplitude = 2.5;
  c.schedule.segments = {{SegmentKind::kRamp, 0.0, 26.9, 0.0, 5.0, 0.0},
                         {SegmentKind::kBump, 26.9, 52.4, 5.0, 0.0, 3.0 / 11.0}};
  c.output = {10, 3, {0.0, 26.9, 300.125}};
  return c;
}

TEST(Case, JsonRoundTripIsExact) {
  const CaseSpec c = everything_changed();
  ASSERT_NO_THROW(validate(c));
  EXPECT_EQ(parse_case(to_json(c)), c);
  EXPECT_EQ(parse_case_text(to_json(c).dump()), c);
  EXPECT_EQ(parse_case(to_json(CaseSpec{})), CaseSpec{});
}

TEST(Case, ResolvedCaseWritesEveryKey) {
  const json j = to_json(CaseSpec{});
  EXPECT_TRUE(j.at("grid").at("dims").is_null());
  EXPECT_EQ(j.at("numerics").at("scheme"), "jst");
  EXPECT_EQ(j.at("numerics").at("multigrid").at("cycle"), "W");
  EXPECT_EQ(j.at("motion").at("coupling"), "trapezoidal");
  EXPECT_EQ(j.at("schedule").at("segments"), json::array());
  EXPECT_EQ(to_json(custom_case())["schedule"]["segments"][0]["type"], "hold");
}

TEST(Case, UnknownKeysNameTheirPath) {
  EXPECT_TRUE(starts_with(parse_error({{"bogus", 1}}), "bogus: unknown key (known: name, grid,"));
  EXPECT_EQ(parse_error({{"grid", {{"presets", "paper"}}}}),
            "grid.presets: unknown key (known: preset, dims, farfield_upstream, wake_length)");
  EXPECT_EQ(parse_error({{"numerics", {{"dissipation", {{"vis5", 1.0}}}}}}),
            "numerics.dissipation.vis5: unknown key (known: vis2, vis4)");
  json j = to_json(custom_case());
  j["schedule"]["segments"][0]["kind"] = "hold";  // the key is "type"
  EXPECT_TRUE(starts_with(parse_error(j), "schedule.segments[0].kind: unknown key (known: type,"));
}

TEST(Case, WrongTypesNameTheirPath) {
  EXPECT_EQ(parse_error({{"flow", {{"mach", "fast"}}}}),
            "flow.mach: expected a number, got \"fast\"");
  EXPECT_EQ(parse_error(json(3)), "case: expected an object, got 3");
  EXPECT_EQ(parse_error({{"grid", json::array()}}), "grid: expected an object, got []");
  EXPECT_EQ(parse_error({{"name", 7}}), "name: expected a string, got 7");
  EXPECT_EQ(parse_error({{"output", {{"snapshot_tau", 5.0}}}}),
            "output.snapshot_tau: expected an array, got 5.0");
  EXPECT_EQ(parse_error({{"grid", {{"dims", {72, 129}}}}}),
            "grid.dims: expected an array of 3 elements, got [72,129]");
  EXPECT_EQ(parse_error({{"flow", {{"mach", nullptr}}}}), "flow.mach: expected a number, got null");
}

TEST(Case, IntegersAreRequiredWhereTheFieldIsAnInt) {
  EXPECT_EQ(parse_error({{"numerics", {{"multigrid", {{"levels", 2.5}}}}}}),
            "numerics.multigrid.levels: expected an integer, got 2.5");
  EXPECT_EQ(parse_error({{"grid", {{"dims", {72.0, 129, 33}}}}}),
            "grid.dims[0]: expected an integer, got 72.0");
  EXPECT_EQ(parse_error({{"output", {{"checkpoint_every", 3000000000}}}}),
            "output.checkpoint_every: 3000000000 is out of the integer range");
  // A double field takes an integer literal.
  EXPECT_EQ(parse_case({{"flow", {{"alpha_deg", 10}}}}).flow.alpha_deg, 10.0);
  EXPECT_EQ(parse_case({{"grid", {{"dims", {37, 65, 17}}}}}).grid.dims, (std::array{37, 65, 17}));
  EXPECT_FALSE(parse_case({{"grid", {{"dims", nullptr}}}}).grid.dims);
}

TEST(Case, EnumsAreReadFromTheirNames) {
  EXPECT_EQ(parse_error({{"numerics", {{"scheme", "upwind"}}}}),
            "numerics.scheme: 'upwind' is not one of jst, roe-muscl, jst-matrix");
  EXPECT_EQ(parse_error({{"numerics", {{"multigrid", {{"cycle", "w"}}}}}}),
            "numerics.multigrid.cycle: 'w' is not one of V, W");
  EXPECT_EQ(parse_error({{"motion", {{"coupling", 1}}}}),
            "motion.coupling: expected a string, got 1");
  const CaseSpec c = parse_case(
      {{"numerics", {{"scheme", "roe-muscl"}}}, {"motion", {{"coupling", "transfer-matrix"}}}});
  EXPECT_EQ(c.numerics.scheme, SchemeKind::kRoeMuscl);
  EXPECT_EQ(c.motion.coupling, CouplingKind::kTransferMatrix);
}

TEST(Case, OutOfRangeValuesNameTheirPath) {
  const json base = to_json(CaseSpec{});
  const auto error = [&](const std::string& pointer, json value) {
    return parse_error(with(base, pointer, std::move(value)));
  };
  EXPECT_TRUE(starts_with(error("/numerics/dissipation/vis4", -1), "numerics.dissipation.vis4: "));
  EXPECT_EQ(error("/flow/mach", 1.2), "flow.mach: 1.2 is not in (0, 1)");
  EXPECT_EQ(error("/time/dtau", 0), "time.dtau: 0 is not in [0.001, 10]");
  EXPECT_EQ(error("/numerics/multigrid/levels", 7),
            "numerics.multigrid.levels: 7 is not in [1, 6]");
  EXPECT_EQ(error("/time/inner_cl_change", -1e-12),
            "time.inner_cl_change: -1e-12 is not in [0, 1]");
  EXPECT_EQ(error("/time/inner_anderson_depth", 21),
            "time.inner_anderson_depth: 21 is not in [0, 20]");
  EXPECT_EQ(error("/time/inner_anderson_depth", -1),
            "time.inner_anderson_depth: -1 is not in [0, 20]");
  EXPECT_TRUE(starts_with(error("/flow/gamma", 2.0), "flow.gamma: "));
  EXPECT_TRUE(
      starts_with(error("/numerics/upwind/entropy_fix", 2.0), "numerics.upwind.entropy_fix: "));
  EXPECT_TRUE(
      starts_with(error("/numerics/upwind/muscl_kappa", 2.0), "numerics.upwind.muscl_kappa: "));
  EXPECT_TRUE(starts_with(error("/numerics/upwind/limiter_epsilon", -1.0),
                          "numerics.upwind.limiter_epsilon: "));
  EXPECT_TRUE(starts_with(error("/grid/preset", "huge"),
                          "grid.preset: 'huge' is not one of fine, paper, medium, coarse, tiny"));
  EXPECT_TRUE(starts_with(error("/grid/dims", {72, 128, 33}), "grid.dims[1]: 128 is not 4 q + 1"));
  EXPECT_TRUE(starts_with(error("/grid/dims", {3, 129, 33}), "grid.dims[0]: 3 is below 4"));
  EXPECT_TRUE(starts_with(error("/grid/farfield_upstream", 1.0), "grid.farfield_upstream: "));
  EXPECT_EQ(error("/schedule/preset", "sine"),
            "schedule.preset: 'sine' is not one of paper, none, custom");
  EXPECT_TRUE(
      starts_with(error("/numerics/smoothing", -0.5), "numerics.smoothing: -0.5 is neither"));
  for (const double smoothing : {-1.0, 0.0, 10.0}) {
    EXPECT_EQ(error("/numerics/smoothing", smoothing), "") << smoothing;
  }
  EXPECT_EQ(error("/numerics/smoother", "sor"),
            "numerics.smoother: 'sor' is not one of rk5, lu-sgs");
  EXPECT_EQ(error("/numerics/lu_sgs/omega", 0.9), "numerics.lu_sgs.omega: 0.9 is not in [1, 4]");
  EXPECT_EQ(error("/numerics/matrix/convective_floor", 1.5),
            "numerics.matrix.convective_floor: 1.5 is not in [0, 1]");
  EXPECT_TRUE(
      starts_with(error("/numerics/lu_sgs/cfl", 0), "numerics.lu_sgs.cfl: 0 is not in (0, "));
  EXPECT_EQ(error("/time/tau_end", 10.3), "") << "tau_end need not be a multiple of dtau";
}

// The bounds that keep a run finite: what a step count or a grid would overflow is refused,
// naming the key the user wrote.
TEST(Case, RunsOfUnboundedCostAreRefused) {
  const json base = to_json(CaseSpec{});
  const auto error = [&](const std::string& pointer, json value) {
    return parse_error(with(base, pointer, std::move(value)));
  };
  EXPECT_EQ(error("/time/tau_end", 1e300), "time.tau_end: 1e+300 is not in [0.5, 1e+05]");
  EXPECT_EQ(error("/time/dtau", 1e-300), "time.dtau: 1e-300 is not in [0.001, 10]");
  json long_run = with(base, "/time/tau_end", 1e5);
  EXPECT_EQ(parse_error(with(long_run, "/time/dtau", 1e-3)),
            "time.tau_end: 1e+05 with time.dtau 0.001 gives 100000000 physical steps, not 1 to "
            "1000000");
  json no_step = with(base, "/time/tau_end", 0.5);
  EXPECT_EQ(parse_error(with(no_step, "/time/dtau", 10.0)),
            "time.tau_end: 0.5 with time.dtau 10 gives 0 physical steps, not 1 to 1000000");
  EXPECT_EQ(physical_steps(parse_case(with(long_run, "/time/dtau", 0.1)).time), 1'000'000);
  EXPECT_EQ(error("/grid/dims", {1025, 1025, 1025}),
            "grid.dims: 1076890625 points is above 16777216");
  EXPECT_EQ(error("/grid/dims", {37, 1029, 17}), "grid.dims[1]: 1029 is above 1025");
  EXPECT_EQ(error("/steady/max_cycles", 100001), "steady.max_cycles: 100001 is not in [1, 100000]");
}

// Nesting is bounded before the text is parsed: a document's recursive walks (dump, copy)
// would overflow the stack at 100,000 levels.
TEST(Case, TextNestedTooDeeplyIsRefused) {
  const std::string deep = std::string(100'000, '[') + std::string(100'000, ']');
  EXPECT_EQ(error_of([&] { parse_case_text(deep); }),
            "case: not valid JSON: nested deeper than 64 arrays and objects at byte 64");
  const std::string at_limit = std::string(64, '[') + std::string(64, ']');
  EXPECT_EQ(parse_json_text(at_limit).size(), 1u);
  // Brackets in strings are text.
  EXPECT_EQ(parse_json_text("{\"name\": \"" + std::string(1000, '[') + "\\\"\"}").size(), 1u);
}

TEST(Case, TextThatIsNotJsonIsRefused) {
  EXPECT_TRUE(
      starts_with(error_of([] { parse_case_text("{\"flow\": "); }), "case: not valid JSON: "));
  EXPECT_TRUE(starts_with(error_of([] { parse_case_text("{\"flow\": {\"mach\": 1e400}}"); }),
                          "case: not valid JSON: "));
}

// With FE_INVALID trapped, an ordered comparison with NaN would stop the test with SIGFPE.
class TrapInvalid {
 public:
  TrapInvalid() { feenableexcept(FE_INVALID); }
  ~TrapInvalid() { fedisableexcept(FE_INVALID); }
  TrapInvalid(const TrapInvalid&) = delete;
  TrapInvalid& operator=(const TrapInvalid&) = delete;
};

TEST(Case, NanAndInfinityAreRefusedBeforeAnyComparison) {
  struct Field {
    const char* path;
    std::function<double&(CaseSpec&)> member;
  };
  const std::vector<Field> fields = {
      {"grid.farfield_upstream", [](CaseSpec& c) -> double& { return c.grid.farfield_upstream; }},
      {"flow.mach", [](CaseSpec& c) -> double& { return c.flow.mach; }},
      {"flow.gamma", [](CaseSpec& c) -> double& { return c.flow.gamma; }},
      {"numerics.dissipation.vis4",
       [](CaseSpec& c) -> double& { return c.numerics.dissipation.vis4; }},
      {"numerics.upwind.entropy_fix",
       [](CaseSpec& c) -> double& { return c.numerics.upwind.entropy_fix; }},
      {"numerics.upwind.muscl_kappa",
       [](CaseSpec& c) -> double& { return c.numerics.upwind.muscl_kappa; }},
      {"numerics.upwind.limiter_epsilon",
       [](CaseSpec& c) -> double& { return c.numerics.upwind.limiter_epsilon; }},
      {"numerics.smoothing", [](CaseSpec& c) -> double& { return c.numerics.smoothing; }},
      {"numerics.lu_sgs.cfl", [](CaseSpec& c) -> double& { return c.numerics.lu_sgs.cfl; }},
      {"numerics.lu_sgs.omega", [](CaseSpec& c) -> double& { return c.numerics.lu_sgs.omega; }},
      {"motion.dphi0_dtau", [](CaseSpec& c) -> double& { return c.motion.dphi0_dtau; }},
      {"schedule.segments[0].tau_end",
       [](CaseSpec& c) -> double& { return c.schedule.segments[0].tau_end; }},
      {"output.snapshot_tau[0]", [](CaseSpec& c) -> double& { return c.output.snapshot_tau[0]; }},
  };
  for (const Field& field : fields) {
    for (const double bad : {std::numeric_limits<double>::quiet_NaN(), kInf, -kInf}) {
      CaseSpec c = custom_case();
      c.output.snapshot_tau = {1.0};
      field.member(c) = bad;
      const std::string message = [&] {
        const TrapInvalid trap;
        return error_of([&] { validate(c); });
      }();
      EXPECT_TRUE(starts_with(message, std::string(field.path) + ": ")) << message;
      EXPECT_NE(message.find(std::isnan(bad) ? "is not a number" : "inf"), std::string::npos)
          << message;
    }
  }
}

TEST(Case, ScheduleSegmentErrorsNameTheSegment) {
  CaseSpec c = custom_case();
  c.schedule.segments = {{SegmentKind::kHold, 0.0, 26.9, 0.0, 0.0, 0.0},
                         {SegmentKind::kRamp, 30.0, 52.4, 0.0, 5.0, 0.0}};
  EXPECT_TRUE(
      starts_with(error_of([&] { validate(c); }), "schedule.segments[1].tau_start: 30 is not"));
  c.schedule.segments[1].tau_start = 26.9;
  EXPECT_NO_THROW(validate(c));
  c.schedule.segments[1].tau_end = 26.9;
  EXPECT_EQ(error_of([&] { validate(c); }),
            "schedule.segments[1].tau_end: 26.9 is not above tau_start 26.9");
  c.schedule.segments[1].tau_end = 52.4;
  c.schedule.segments[1].delta_end_deg = 12.0;
  EXPECT_EQ(error_of([&] { validate(c); }),
            "schedule.segments[1].delta_end_deg: 12 is not in [-10, 10]");
  c.schedule.segments = {{SegmentKind::kHold, 1.0, 26.9, 0.0, 0.0, 0.0}};
  EXPECT_TRUE(
      starts_with(error_of([&] { validate(c); }), "schedule.segments[0].tau_start: 1 is not 0"));
  c.schedule.segments.clear();
  EXPECT_TRUE(starts_with(error_of([&] { validate(c); }), "schedule.segments: "));
  c = custom_case();
  c.schedule.preset = "paper";
  EXPECT_TRUE(starts_with(error_of([&] { validate(c); }), "schedule.segments: must be empty"));
}

TEST(Case, SnapshotTimesAscend) {
  CaseSpec c;
  c.output.snapshot_tau = {10.0, 20.0, 20.0};
  EXPECT_TRUE(
      starts_with(error_of([&] { validate(c); }), "output.snapshot_tau[2]: 20 is not above"));
  c.output.snapshot_tau = {-1.0};
  EXPECT_EQ(error_of([&] { validate(c); }), "output.snapshot_tau[0]: -1 is not in [0, 1e+06]");
}

// The fingerprint hashes to_json, and the exact round trip shows that to_json carries every
// field; so here it is enough that equal cases agree and one changed field tells them apart.
TEST(Case, FingerprintFollowsTheCase) {
  const CaseSpec base;
  const std::string print = case_fingerprint(base);
  EXPECT_EQ(print.size(), 64u);
  EXPECT_EQ(print.find_first_not_of("0123456789abcdef"), std::string::npos) << print;
  EXPECT_EQ(case_fingerprint(CaseSpec{}), print);
  EXPECT_EQ(case_fingerprint(parse_case_text(to_json(base).dump(2))), print);
  CaseSpec other = base;
  other.numerics.dissipation.vis4 = 1.75;
  EXPECT_NE(case_fingerprint(other), print);
  other = base;
  other.output.snapshot_tau = {1.0};
  EXPECT_NE(case_fingerprint(other), print);
}

TEST(Case, DottedPathsReadAndReplaceValues) {
  json j = to_json(CaseSpec{});
  EXPECT_EQ(get_path(j, "numerics.dissipation.vis4"), 2.0);
  EXPECT_EQ(get_path(j, "flow"), to_json(CaseSpec{})["flow"]);
  set_path(j, "numerics.dissipation.vis4", 1.75);
  EXPECT_EQ(parse_case(j).numerics.dissipation.vis4, 1.75);

  EXPECT_EQ(error_of([&] { set_path(j, "numerics.dissipation.vis5", 1.0); }),
            "numerics.dissipation.vis5: unknown key 'vis5'");
  EXPECT_EQ(error_of([&] { set_path(j, "numerics.dissipatio.vis4", 1.0); }),
            "numerics.dissipatio.vis4: unknown key 'dissipatio'");
  EXPECT_EQ(error_of([&] { set_path(j, "flow.mach.x", 1.0); }), "flow.mach.x: unknown key 'x'");
  EXPECT_EQ(error_of([&] { get_path(j, "time.tau"); }), "time.tau: unknown key 'tau'");
  EXPECT_EQ(error_of([&] { get_path(j, ""); }), "case: unknown key ''");
  EXPECT_EQ(error_of([&] { set_path(j, "numerics.dissipation.vis4", -1.0); }), "")
      << "the value is checked when the case is parsed";
  EXPECT_TRUE(starts_with(parse_error(j), "numerics.dissipation.vis4: "));

  // An absent optional object is set whole: it has no keys to reach into.
  j = to_json(CaseSpec{});
  EXPECT_EQ(error_of([&] { set_path(j, "time.inner_multigrid.levels", 2); }),
            "time.inner_multigrid: is null: set it as a whole, as a JSON object");
  set_path(j, "time.inner_multigrid", json{{"levels", 2}});
  set_path(j, "time.inner_multigrid.levels", 1);
  EXPECT_EQ(parse_case(j).time.inner_multigrid->levels, 1);
}

// Dual time's multigrid is the steady one unless time.inner_multigrid gives another, whose
// missing keys take their defaults and whose values are checked under its own path.
TEST(Case, InnerMultigridIsTheNumericsOnesUnlessGiven) {
  CaseSpec spec;
  spec.numerics.multigrid.levels = 4;
  spec.numerics.multigrid.cycle = CycleKind::kV;
  EXPECT_EQ(inner_numerics(spec), spec.numerics);

  json j = to_json(spec);
  j["time"]["inner_multigrid"] = {{"levels", 2}};
  const CaseSpec shallow = parse_case(j);
  const NumericsSettings inner = inner_numerics(shallow);
  EXPECT_EQ(inner.multigrid.levels, 2);
  EXPECT_EQ(inner.multigrid.cycle, CycleKind::kW);  // the default, not numerics.multigrid's
  EXPECT_EQ(shallow.numerics, spec.numerics);
  NumericsSettings rest = inner;
  rest.multigrid = shallow.numerics.multigrid;
  EXPECT_EQ(rest, shallow.numerics);
  EXPECT_EQ(parse_case(to_json(shallow)), shallow);
  EXPECT_NE(case_fingerprint(shallow), case_fingerprint(spec));

  EXPECT_EQ(parse_error(with(j, "/time/inner_multigrid/levels", 0)),
            "time.inner_multigrid.levels: 0 is not in [1, 6]");
  EXPECT_EQ(parse_error(with(j, "/time/inner_multigrid/pre_sweeps", 0)),
            "time.inner_multigrid.pre_sweeps: 0 is below 1");
  EXPECT_TRUE(starts_with(parse_error(with(j, "/time/inner_multigrid/sweeps", 2)),
                          "time.inner_multigrid.sweeps: unknown key"));
}

TEST(Case, RestartFromRecordsAStoredRunAndItsChecksum) {
  json j = to_json(CaseSpec{});
  EXPECT_EQ(j["steady"]["restart_from"], nullptr);
  j["steady"]["restart_from"] = {{"run", 7}};
  const CaseSpec given = parse_case(j);
  ASSERT_TRUE(given.steady.restart_from);
  EXPECT_EQ(given.steady.restart_from->run, 7);
  EXPECT_EQ(given.steady.restart_from->sha256, "");
  EXPECT_EQ(parse_case(to_json(given)), given);
  EXPECT_NE(case_fingerprint(given), case_fingerprint(CaseSpec{}));

  EXPECT_EQ(parse_error(with(j, "/steady/restart_from/run", 0)),
            "steady.restart_from.run: 0 is below 1");
  EXPECT_EQ(parse_error(with(j, "/steady/restart_from/sha256", "ABC")),
            "steady.restart_from.sha256: 'ABC' is not 64 lower-case hex digits");
  EXPECT_EQ(parse_error(with(j, "/steady/restart_from/sha256", std::string(64, 'a'))), "");
  EXPECT_TRUE(starts_with(parse_error(with(j, "/steady/restart_from/path", "/etc/passwd")),
                          "steady.restart_from.path: unknown key"));
}

TEST(Case, ASegmentWithoutItsEndIsRefusedNamingIt) {
  json j = to_json(custom_case());
  j["schedule"]["segments"][0].erase("tau_end");
  EXPECT_EQ(parse_error(j), "schedule.segments[0].tau_end: 0 is not above tau_start 0");
}

TEST(CaseModel, Level2CaseRoundTripsWithItsTable) {
  const CaseSpec spec = level2_case();
  const json j = to_json(spec);
  EXPECT_EQ(j["model"]["engine"], "level2");
  EXPECT_EQ(j["model"]["table"]["up"]["cl"], json({0.01, 0.0, -0.01}));
  EXPECT_EQ(parse_case(j), spec);
  EXPECT_NE(case_fingerprint(spec), case_fingerprint(CaseSpec{}));
}

TEST(CaseModel, RefusesALevel2CaseWithoutItsTableOrAtAnotherFlow) {
  json j = to_json(level2_case());
  j["model"]["table"] = nullptr;
  EXPECT_TRUE(starts_with(parse_error(j), "model.table: the level-2 engines need a table"));
  j = to_json(level2_case());
  j["flow"]["alpha_deg"] = 20.0;
  EXPECT_EQ(parse_error(j), "model.table.alpha_deg: 17 is not flow.alpha_deg 20");
  j = to_json(level2_case());
  j["model"]["table"]["down"]["cl_delta"] = json({0.05});
  EXPECT_TRUE(starts_with(parse_error(j), "model.table.down.cl_delta: "));
  j = to_json(level2_case());
  j["model"]["table"]["phi_deg"] = json({-10.0, 10.0, 0.0});
  EXPECT_TRUE(starts_with(parse_error(j), "model.table.phi_deg: "));
  j = to_json(level2_case());
  j["model"]["table"]["extra"] = 1;
  EXPECT_TRUE(starts_with(parse_error(j), "model.table.extra: unknown key"));
}

TEST(CaseModel, RefusesADatabaseSweepThatCannotBeBuilt) {
  const json base = to_json(CaseSpec{});
  json j = base;
  j["database"]["delta_deg"] = json({-5.0, 5.0});
  EXPECT_EQ(parse_error(j), "database.delta_deg: must include 0 (the table's C_l is at delta = 0)");
  j["database"]["delta_deg"] = json({0.0, 5.0, 5.0});
  EXPECT_EQ(parse_error(j), "database.delta_deg[2]: 5 is listed twice");
  j = base;
  j["database"]["phi_step_deg"] = 3.0;
  EXPECT_TRUE(starts_with(parse_error(j), "database.phi_step_deg: 3 does not divide"));
  j = base;
  j["database"]["phi_max_deg"] = -40.0;
  EXPECT_EQ(parse_error(j), "database.phi_max_deg: -40 is not above phi_min_deg -40");
}

// case.schema.json, walked alongside the parser. A node with "properties" is an object; an array
// whose items have properties is walked into its element [0]; every other node is a leaf.
struct SchemaNode {
  std::string path;     // as in error messages: schedule.segments[0].tau_end
  std::string pointer;  // JSON pointer into a case: /schedule/segments/0/tau_end
  json schema;
  bool leaf;
  bool required;  // in its object's "required": it has no default
};

void walk_schema(const json& node,
                 const std::string& path,
                 const std::string& pointer,
                 bool required,
                 std::vector<SchemaNode>& out) {
  const bool object = node.contains("properties");
  const bool object_array = node.contains("items") && node["items"].contains("properties");
  if (!path.empty()) out.push_back({path, pointer, node, !object && !object_array, required});
  if (object) {
    EXPECT_EQ(node.value("additionalProperties", json(true)), json(false)) << path;
    const json names = node.value("required", json::array());
    for (const auto& [key, child] : node["properties"].items()) {
      const bool needed = std::find(names.begin(), names.end(), key) != names.end();
      walk_schema(child, path.empty() ? key : path + "." + key, pointer + "/" + key, needed, out);
    }
  } else if (object_array) {
    walk_schema(node["items"], path + "[0]", pointer + "/0", false, out);
  }
}

void leaf_paths(const json& j, const std::string& path, std::set<std::string>& out) {
  if (j.is_object()) {
    for (const auto& [key, child] : j.items()) {
      leaf_paths(child, path.empty() ? key : path + "." + key, out);
    }
  } else if (j.is_array() && !j.empty() && j[0].is_object()) {
    leaf_paths(j[0], path + "[0]", out);
  } else {
    out.insert(path);
  }
}

class CaseSchema : public ::testing::Test {
 protected:
  void SetUp() override {
    std::ifstream file(std::string(ROLLSIM_SOURCE_DIR) + "/schema/case.schema.json");
    ASSERT_TRUE(file) << "schema/case.schema.json";
    const json schema = json::parse(file);
    EXPECT_EQ(schema.at("$schema"), "https://json-schema.org/draft/2020-12/schema");
    walk_schema(schema, "", "", false, nodes_);
    ASSERT_FALSE(nodes_.empty());
  }

  // A valid case to vary one key in: with one segment when the key is a segment's.
  static json base_for(const std::string& pointer) {
    return to_json(pointer.starts_with("/schedule/segments/") ? custom_case() : CaseSpec{});
  }

  std::vector<SchemaNode> nodes_;
};

TEST_F(CaseSchema, HasTheParsersKeys) {
  std::set<std::string> schema_leaves;
  for (const SchemaNode& node : nodes_) {
    if (node.leaf) schema_leaves.insert(node.path);
  }
  std::set<std::string> parser_leaves;
  leaf_paths(to_json(custom_case()), "", parser_leaves);
  for (const std::string& path : schema_leaves) EXPECT_TRUE(parser_leaves.contains(path)) << path;
  for (const std::string& path : parser_leaves) EXPECT_TRUE(schema_leaves.contains(path)) << path;
}

TEST_F(CaseSchema, HasTheParsersDefaults) {
  CaseSpec with_default_segment;
  with_default_segment.schedule.segments.emplace_back();
  const json defaults = to_json(with_default_segment);
  const json no_segments = to_json(CaseSpec{});
  for (const SchemaNode& node : nodes_) {
    // A required key has no default: one would contradict its being required (and, for a
    // segment's tau_end, its own exclusiveMinimum).
    if (node.required) {
      EXPECT_FALSE(node.schema.contains("default")) << node.path;
      continue;
    }
    if (!node.leaf && !node.schema.contains("default")) continue;
    ASSERT_TRUE(node.schema.contains("default")) << node.path;
    ASSERT_TRUE(node.schema.contains("description")) << node.path;
    const json& resolved = node.leaf ? defaults : no_segments;
    const json::json_pointer pointer(node.pointer);
    if (!resolved.contains(pointer)) continue;  // HasTheParsersKeys names it
    const json& parser = resolved[pointer];
    EXPECT_EQ(node.schema["default"], parser) << node.path;
    if (node.schema["type"] == "integer") {
      EXPECT_TRUE(parser.is_number_integer()) << node.path;
    } else if (node.schema["type"] == "number") {
      EXPECT_TRUE(parser.is_number_float()) << node.path;
    }
  }
}

TEST_F(CaseSchema, HasTheParsersTypes) {
  for (const SchemaNode& node : nodes_) {
    if (!node.leaf) continue;
    const json base = base_for(node.pointer);
    const bool is_string = node.schema["type"] == "string";
    EXPECT_TRUE(starts_with(parse_error(with(base, node.pointer, is_string ? json(1) : json("x"))),
                            node.path + ": expected "));
    if (node.schema["type"] == "integer") {
      EXPECT_TRUE(starts_with(parse_error(with(base, node.pointer, 2.5)),
                              node.path + ": expected an integer, got 2.5"));
    }
  }
}

TEST_F(CaseSchema, HasTheParsersEnums) {
  for (const SchemaNode& node : nodes_) {
    if (!node.schema.contains("enum")) continue;
    const json base = base_for(node.pointer);
    for (const json& value : node.schema["enum"]) {
      // schedule.preset custom is the one value that needs more: its segments.
      // and the level-2 engines, their table.
      const json valid = value == "custom"                                ? to_json(custom_case())
                         : value.get<std::string>().starts_with("level2") ? to_json(level2_case())
                                                                          : base;
      EXPECT_EQ(parse_error(with(valid, node.pointer, value)), "") << node.path << " = " << value;
    }
    EXPECT_TRUE(starts_with(parse_error(with(base, node.pointer, "no-such-value")),
                            node.path + ": 'no-such-value' is not one of"));
  }
}

// Each bound of the schema, against the parser: the bound itself and the next representable
// value beyond it (the next integer for integers).
void expect_bounds(const json& base,
                   const std::string& pointer,
                   const std::string& path,
                   const json& schema) {
  const bool integer = schema.contains("type") && schema["type"] == "integer";
  const auto step = [&](double value, double direction) {
    return integer ? json(static_cast<int>(value + direction))
                   : json(std::nextafter(value, direction * kInf));
  };
  const auto accepted = [&](const json& value) {
    EXPECT_EQ(parse_error(with(base, pointer, value)), "") << path << " = " << value;
  };
  const auto refused = [&](const json& value) {
    EXPECT_TRUE(starts_with(parse_error(with(base, pointer, value)), path + ": "))
        << path << " = " << value;
  };
  if (schema.contains("minimum")) {
    accepted(schema["minimum"]);
    refused(step(schema["minimum"].get<double>(), -1.0));
  }
  if (schema.contains("exclusiveMinimum")) {
    refused(schema["exclusiveMinimum"]);
    accepted(step(schema["exclusiveMinimum"].get<double>(), 1.0));
  }
  if (schema.contains("maximum")) {
    accepted(schema["maximum"]);
    refused(step(schema["maximum"].get<double>(), 1.0));
  }
  if (schema.contains("exclusiveMaximum")) {
    refused(schema["exclusiveMaximum"]);
    accepted(step(schema["exclusiveMaximum"].get<double>(), -1.0));
  }
}

// Every number of a case is bounded on both sides, so that no value makes a run overflow or
// never end. Some are bounded otherwise: a segment starts where the one before ends, a database
// is an id of the integer range, the roll angles of a database bound each other (min < max), and
// its step divides their span.
TEST_F(CaseSchema, EveryNumberHasARange) {
  const auto bounded = [](const json& schema, const std::string& path) {
    if (schema.value("type", json()) != "number" && schema.value("type", json()) != "integer") {
      return;
    }
    EXPECT_TRUE(schema.contains("minimum") || schema.contains("exclusiveMinimum")) << path;
    EXPECT_TRUE(schema.contains("maximum") || schema.contains("exclusiveMaximum")) << path;
  };
  for (const SchemaNode& node : nodes_) {
    if (!node.leaf || node.path.starts_with("model.table") ||
        node.path == "schedule.segments[0].tau_start" || node.path == "model.database" ||
        node.path.starts_with("database.phi_")) {
      continue;
    }
    if (node.schema.contains("anyOf")) continue;  // numerics.smoothing: -1 or [0, 10]
    for (const json& element : node.schema.value("prefixItems", json::array())) {
      bounded(element, node.path + "[]");
    }
    if (node.schema.contains("items")) bounded(node.schema["items"], node.path + "[]");
    bounded(node.schema, node.path);
  }
}

TEST_F(CaseSchema, HasTheParsersRanges) {
  for (const SchemaNode& node : nodes_) {
    if (!node.leaf) continue;
    expect_bounds(base_for(node.pointer), node.pointer, node.path, node.schema);
    // Arrays of numbers: vary one element of an array that holds each element's minimum.
    std::vector<json> elements;
    if (node.schema.contains("prefixItems")) {
      elements.assign(node.schema["prefixItems"].begin(), node.schema["prefixItems"].end());
    } else if (node.schema.contains("items")) {
      elements = {node.schema["items"]};
    }
    if (elements.empty() || !elements[0].contains("minimum")) continue;
    json array = json::array();
    for (const json& element : elements) array.push_back(element.at("minimum"));
    // A list's other elements are its defaults (database.delta_deg must keep its 0).
    if (node.schema.contains("items")) {
      for (const json& element : node.schema["default"]) array.push_back(element);
    }
    const json base = with(base_for(node.pointer), node.pointer, array);
    for (std::size_t n = 0; n < elements.size(); ++n) {
      expect_bounds(base,
                    node.pointer + "/" + std::to_string(n),
                    node.path + "[" + std::to_string(n) + "]",
                    elements[n]);
    }
  }
}

}  // namespace
}  // namespace rollsim

namespace rollsim {
namespace {

std::string read_text_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The bundled case files are cases: they parse, and they say what their names promise.
TEST(StudyCases, EveryBundledCaseParses) {
  const std::filesystem::path dir = std::filesystem::path(ROLLSIM_SOURCE_DIR) / "studies/cases";
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().string());
    const CaseSpec spec = parse_case_text(read_text_file(entry.path()));
    const std::string stem = entry.path().stem().string();
    EXPECT_EQ(spec.grid.preset, stem.substr(0, stem.find('-')));
    EXPECT_EQ(spec.schedule.preset, "paper");
    EXPECT_EQ(spec.numerics.dissipation.vis4, 2.0);
    EXPECT_EQ(spec.motion.coupling, CouplingKind::kTrapezoidal);
    EXPECT_EQ(spec.time.tau_end, 400.0);
    ++files;
  }
  EXPECT_EQ(files, 4);
}

CaseSpec bundled_case(const std::string& name) {
  return parse_case_text(read_text_file(std::filesystem::path(ROLLSIM_SOURCE_DIR) /
                                        "studies/cases" / (name + ".json")));
}

// The LU-SGS variant of the paper case is the paper case with the implicit smoother, inner
// criteria of residual drop (its C_l settles long before its flow does), extrapolated and
// Anderson-accelerated inner cycles, nothing else.
TEST(StudyCases, TheLuSgsPaperCaseDiffersOnlyInTheSmootherAndTheInnerIterations) {
  CaseSpec lu_sgs = bundled_case("paper-lu-sgs");
  const CaseSpec paper = bundled_case("paper");
  EXPECT_EQ(lu_sgs.numerics.smoother, SmootherKind::kLuSgs);
  EXPECT_EQ(lu_sgs.time.inner_residual_drop, 1.4);
  EXPECT_LT(lu_sgs.time.inner_cl_change, paper.time.inner_cl_change);
  EXPECT_EQ(lu_sgs.time.inner_start, InnerStartKind::kExtrapolated);
  EXPECT_EQ(lu_sgs.time.inner_anderson_depth, 10);
  lu_sgs.name = paper.name;
  lu_sgs.numerics.smoother = paper.numerics.smoother;
  lu_sgs.time.inner_max_cycles = paper.time.inner_max_cycles;
  lu_sgs.time.inner_residual_drop = paper.time.inner_residual_drop;
  lu_sgs.time.inner_cl_change = paper.time.inner_cl_change;
  lu_sgs.time.inner_start = paper.time.inner_start;
  lu_sgs.time.inner_anderson_depth = paper.time.inner_anderson_depth;
  EXPECT_EQ(to_json(lu_sgs), to_json(paper));
}

}  // namespace
}  // namespace rollsim
