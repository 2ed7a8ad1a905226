// SPDX-License-Identifier: MIT
#include "io/checkpoint.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "io/history_file.hpp"
#include "scratch_files.hpp"

namespace rollsim::io {
namespace {

namespace fs = std::filesystem;
using flow::SimulationState;
using flow::StepRecord;
using testing::corrupt_dataset;
using testing::expect_runtime_error_naming;
using testing::ScratchDirectory;
using testing::split_csv_row;

// Any finite double, every exponent and sign (subnormals and -0 too): exactness is bit for bit.
double random_double(std::mt19937_64& rng) {
  for (;;) {
    const double value = std::bit_cast<double>(rng());
    if (std::isfinite(value)) return value;
  }
}

StepRecord random_record(std::mt19937_64& rng, int step) {
  auto r = [&] { return random_double(rng); };
  StepRecord s;
  s.step = step;
  s.tau = r();
  s.phi_deg = r();
  s.dphi_dtau = r();
  s.Cl = r();
  s.delta_deg = r();
  s.CL = r();
  s.CD = r();
  s.Cn = r();
  s.inner_cycles = static_cast<int>(rng());
  s.inner_residual = r();
  s.inner_drop_orders = r();
  // Both, either or neither vortex burst over the wing.
  if (step % 2 == 0) s.breakdown_port_x = r();
  if (step % 3 != 1) s.breakdown_starboard_x = r();
  return s;
}

Array3<Cons> random_cells(std::mt19937_64& rng) {
  Array3<Cons> U(3, 4, 2, Cons());
  for (Cons& c : U) {
    for (int v = 0; v < 5; ++v) c[v] = random_double(rng);
  }
  return U;
}

// The state after `step` physical steps, every number random; level n - 1 exists for step > 0.
SimulationState synthetic_state(int step, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto r = [&] { return random_double(rng); };
  SimulationState s;
  s.step = step;
  s.roll.state = {r(), r()};
  s.roll.cl = r();
  s.pose = {r(), r()};
  s.U = random_cells(rng);
  if (step > 0) {
    s.roll.state_prev = {r(), r()};
    s.roll.cl_prev = r();
    s.roll.has_prev = true;
    s.pose_prev = {r(), r()};
    s.U_prev = random_cells(rng);
  }
  for (int n = 0; n <= step; ++n) s.history.push_back(random_record(rng, n));
  return s;
}

// Every double of a state outside its arrays, as bits (== would take -0 for 0).
std::vector<std::uint64_t> scalar_bits(const SimulationState& s) {
  std::vector<double> v = {s.roll.state.phi,
                           s.roll.state.rate,
                           s.roll.cl,
                           s.roll.state_prev.phi,
                           s.roll.state_prev.rate,
                           s.roll.cl_prev,
                           s.pose.phi,
                           s.pose.delta_deg,
                           s.pose_prev.phi,
                           s.pose_prev.delta_deg};
  for (const StepRecord& h : s.history) {
    v.insert(v.end(),
             {h.tau,
              h.phi_deg,
              h.dphi_dtau,
              h.Cl,
              h.delta_deg,
              h.CL,
              h.CD,
              h.Cn,
              h.inner_residual,
              h.inner_drop_orders,
              h.breakdown_port_x.value_or(0.0),
              h.breakdown_starboard_x.value_or(0.0)});
  }
  std::vector<std::uint64_t> bits;
  for (double x : v) bits.push_back(std::bit_cast<std::uint64_t>(x));
  return bits;
}

static_assert(sizeof(Cons) == 5 * sizeof(double), "Cons is five doubles with no padding");

bool same_cells(const Array3<Cons>& a, const Array3<Cons>& b) {
  return a.ni() == b.ni() && a.nj() == b.nj() && a.nk() == b.nk() &&
         (a.size() == 0 || std::memcmp(a.data(), b.data(), a.size() * sizeof(Cons)) == 0);
}

void expect_bitwise_equal(const SimulationState& read, const SimulationState& written) {
  EXPECT_TRUE(read == written);
  EXPECT_EQ(read.step, written.step);
  EXPECT_TRUE(same_cells(read.U, written.U));
  EXPECT_TRUE(same_cells(read.U_prev, written.U_prev));
  EXPECT_EQ(scalar_bits(read), scalar_bits(written));
}

const CheckpointMeta kMeta = {"{\"motion\": {\"coupling\": \"bdf2\"}}", "fp-a1b2c3", "run-7"};

TEST(Checkpoint, RoundTripAfterSomeStepsIsBitwiseExact) {
  const ScratchDirectory dir;
  const std::string path = dir.file("after.h5");
  const SimulationState written = synthetic_state(4, 11);
  ASSERT_EQ(written.U_prev.size(), 24u);
  write_checkpoint(path, kMeta, 0.2, written);
  const Checkpoint read = read_checkpoint(path);
  EXPECT_TRUE(read.meta == kMeta);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(read.tau), std::bit_cast<std::uint64_t>(0.2));
  expect_bitwise_equal(read.state, written);
  // Written atomically: no temporary file is left.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

TEST(Checkpoint, RoundTripOfTheStartIsBitwiseExact) {
  const ScratchDirectory dir;
  const std::string path = dir.file("start.h5");
  const SimulationState written = synthetic_state(0, 12);
  ASSERT_EQ(written.U_prev.size(), 0u);
  ASSERT_FALSE(written.roll.has_prev);
  // Non-ASCII text and an empty string survive as UTF-8.
  const CheckpointMeta meta = {"{\"note\": \"\xce\xb4 = 10\xc2\xb0\"}", "fp-0", ""};
  write_checkpoint(path, meta, 0.0, written);
  const Checkpoint read = read_checkpoint(path);
  EXPECT_TRUE(read.meta == meta);
  EXPECT_EQ(read.tau, 0.0);
  expect_bitwise_equal(read.state, written);
}

// An attribute of the root as HDF5 itself sees it: its type class (H5T_NO_CLASS if missing).
H5T_class_t root_attribute_class(hid_t file, const char* name, bool* variable_utf8 = nullptr) {
  if (H5Aexists(file, name) <= 0) return H5T_NO_CLASS;
  const hid_t attr = H5Aopen(file, name, H5P_DEFAULT);
  const hid_t type = H5Aget_type(attr);
  const H5T_class_t type_class = H5Tget_class(type);
  if (variable_utf8 != nullptr) {
    *variable_utf8 = type_class == H5T_STRING && H5Tis_variable_str(type) > 0 &&
                     H5Tget_cset(type) == H5T_CSET_UTF8;
  }
  H5Tclose(type);
  H5Aclose(attr);
  return type_class;
}

TEST(Checkpoint, RootAttributesAreThereForOtherReaders) {
  const ScratchDirectory dir;
  const std::string path = dir.file("attributes.h5");
  write_checkpoint(path, kMeta, 0.15, synthetic_state(3, 13));
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  EXPECT_EQ(root_attribute_class(file, "layout_version"), H5T_INTEGER);
  EXPECT_EQ(root_attribute_class(file, "step"), H5T_INTEGER);
  EXPECT_EQ(root_attribute_class(file, "tau"), H5T_FLOAT);
  for (const char* name : {"fingerprint", "run_id", "case", "build", "kind"}) {
    bool variable_utf8 = false;
    EXPECT_EQ(root_attribute_class(file, name, &variable_utf8), H5T_STRING) << name;
    EXPECT_TRUE(variable_utf8) << name;
  }
  long step = 0;
  const hid_t attr = H5Aopen(file, "step", H5P_DEFAULT);
  EXPECT_GE(H5Aread(attr, H5T_NATIVE_LONG, &step), 0);
  EXPECT_EQ(step, 3);
  H5Aclose(attr);
  H5Fclose(file);
}

// %.17g reads back as the same double in any language.
std::string exact_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

TEST(Checkpoint, H5pyReadsItWithoutRollsim) {
  // scripts/setup installs python3-h5py: without it the setup is broken, not the test optional.
  if (std::system("/usr/bin/python3 -c 'import h5py' 2>/dev/null") != 0) {
    FAIL() << "/usr/bin/python3 has no h5py (scripts/setup installs python3-h5py)";
  }
  const ScratchDirectory dir;
  const std::string path = dir.file("h5py.h5");
  const SimulationState s = synthetic_state(2, 14);
  write_checkpoint(path, kMeta, 0.1, s);
  const std::string script = dir.file("check.py");
  std::ofstream(script) << R"(import math, sys, h5py
f = h5py.File(sys.argv[1], "r")
a = f.attrs
assert a["layout_version"] == 1 and a["step"] == 2 and a["tau"] == 0.1, dict(a)
assert a["fingerprint"] == sys.argv[2] and isinstance(a["case"], str), dict(a)
assert f["flow/U"].shape == (2, 4, 3, 5) and f["flow/U_prev"].shape == (2, 4, 3, 5)
assert f["flow/U"][1, 2, 0, 3] == float(sys.argv[3])
assert f["roll/state"][2] == float(sys.argv[4])
assert list(f["history/step"][:]) == [0, 1, 2]
assert math.isnan(f["history/breakdown_port_x"][1])
)";
  const std::string command = "/usr/bin/python3 " + script + " " + path + " " + kMeta.fingerprint +
                              " " + exact_text(s.U(0, 2, 1)[3]) + " " + exact_text(s.roll.cl);
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
}

TEST(Checkpoint, H5dumpReadsIt) {
  if (std::system("command -v h5dump >/dev/null") != 0) {
    FAIL() << "no h5dump (scripts/setup installs hdf5-tools)";
  }
  const ScratchDirectory dir;
  const std::string path = dir.file("h5dump.h5");
  write_checkpoint(path, kMeta, 0.1, synthetic_state(1, 15));
  const std::string command = "h5dump " + path + " >/dev/null";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
}

TEST(Checkpoint, DamagedFlowDataIsReportedNamingFileAndDataset) {
  const ScratchDirectory dir;
  const std::string path = dir.file("damaged.h5");
  write_checkpoint(path, kMeta, 0.1, synthetic_state(2, 16));
  corrupt_dataset(path, "/flow/U_prev");
  expect_runtime_error_naming([&] { read_checkpoint(path); }, path, "/flow/U_prev");
}

std::string file_text(const std::string& path) {
  std::ifstream is(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(is), std::istreambuf_iterator<char>()};
}

// Attributes have no Fletcher32; the checksum of the object header that holds them catches this.
TEST(Checkpoint, DamagedRootAttributeIsReportedNamingTheFile) {
  const ScratchDirectory dir;
  const std::string path = dir.file("attribute.h5");
  const double tau = 0.123456789012345;
  write_checkpoint(path, kMeta, tau, synthetic_state(1, 16));
  const std::size_t at =
      file_text(path).find(std::string(reinterpret_cast<const char*>(&tau), sizeof tau));
  ASSERT_NE(at, std::string::npos);
  testing::overwrite_bytes(path, at, 1, 0x5A);
  expect_runtime_error_naming([&] { read_checkpoint(path); }, path);
}

// Opens a checkpoint for writing with the HDF5 C API, to take it apart.
template <class Edit>
void edit_file(const std::string& path, Edit edit) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  edit(file);
  H5Fclose(file);
}

// Replaces a dataset by a 1-D one of other values (an unchunked float64 dataset).
void replace_dataset(hid_t file, const char* name, const std::vector<double>& values) {
  EXPECT_GE(H5Ldelete(file, name, H5P_DEFAULT), 0) << name;
  const hsize_t length = values.size();
  const hid_t space = H5Screate_simple(1, &length, nullptr);
  const hid_t set =
      H5Dcreate2(file, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  EXPECT_GE(H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0);
  H5Dclose(set);
  H5Sclose(space);
}

TEST(Checkpoint, MissingDatasetIsReportedNamingFileAndDataset) {
  const ScratchDirectory dir;
  const std::string path = dir.file("missing.h5");
  write_checkpoint(path, kMeta, 0.1, synthetic_state(2, 17));
  edit_file(path,
            [](hid_t file) { EXPECT_GE(H5Ldelete(file, "/roll/state_prev", H5P_DEFAULT), 0); });
  expect_runtime_error_naming([&] { read_checkpoint(path); }, path, "/roll/state_prev");
}

TEST(Checkpoint, WrongShapeIsReportedNamingFileAndDataset) {
  const ScratchDirectory dir;
  const std::string path = dir.file("shape.h5");
  write_checkpoint(path, kMeta, 0.1, synthetic_state(2, 18));
  edit_file(path, [](hid_t file) { replace_dataset(file, "/grid/pose", {0.1, 0.2, 0.3}); });
  expect_runtime_error_naming([&] { read_checkpoint(path); }, path, "/grid/pose");
}

// A run directory with its store; the state of step n is synthetic_state(n, n).
class RunDirectory : public ::testing::Test {
 protected:
  std::string write(int step, const CheckpointMeta& meta = kMeta) {
    return store_.write(meta, 0.05 * step, synthetic_state(step, step));
  }
  std::string checkpoint(const std::string& name) const {
    return (dir_.path() / "checkpoints" / name).string();
  }

  ScratchDirectory dir_;
  CheckpointStore store_{dir_.path().string()};
  std::vector<std::string> warnings_;
};

TEST_F(RunDirectory, KeepsTheTwoNewestGenerations) {
  EXPECT_EQ(write(1), checkpoint("step-00000001.h5"));
  write(2);
  EXPECT_EQ(write(3), checkpoint("step-00000003.h5"));
  EXPECT_EQ(
      store_.list(),
      (std::vector<std::string>{checkpoint("step-00000003.h5"), checkpoint("step-00000002.h5")}));
  EXPECT_EQ(
      std::distance(fs::directory_iterator(dir_.path() / "checkpoints"), fs::directory_iterator()),
      2);
  const std::optional<Checkpoint> newest = store_.load_newest(kMeta.fingerprint, warnings_);
  ASSERT_TRUE(newest.has_value());
  EXPECT_TRUE(newest->meta == kMeta);
  EXPECT_EQ(newest->tau, 0.05 * 3);
  expect_bitwise_equal(newest->state, synthetic_state(3, 3));
  EXPECT_TRUE(warnings_.empty());
}

TEST_F(RunDirectory, WithoutCheckpointsThereIsNothingToLoad) {
  EXPECT_TRUE(store_.list().empty());
  EXPECT_FALSE(store_.load_newest(kMeta.fingerprint, warnings_).has_value());
  EXPECT_TRUE(warnings_.empty());
}

// The newest is unreadable: the previous generation is loaded and the newest named in a warning.
void expect_fallback_to_step_2(const CheckpointStore& store,
                               const std::string& newest,
                               std::vector<std::string>& warnings) {
  const std::optional<Checkpoint> loaded = store.load_newest(kMeta.fingerprint, warnings);
  ASSERT_TRUE(loaded.has_value());
  expect_bitwise_equal(loaded->state, synthetic_state(2, 2));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find(newest), std::string::npos) << warnings[0];
}

TEST_F(RunDirectory, DamagedNewestFallsBackToThePreviousGeneration) {
  write(1);
  write(2);
  const std::string newest = write(3);
  corrupt_dataset(newest, "/flow/U");
  expect_fallback_to_step_2(store_, newest, warnings_);
  EXPECT_NE(warnings_[0].find("/flow/U"), std::string::npos) << warnings_[0];
}

TEST_F(RunDirectory, TruncatedNewestFallsBackToThePreviousGeneration) {
  write(2);
  const std::string newest = write(3);
  fs::resize_file(newest, fs::file_size(newest) / 2);
  expect_fallback_to_step_2(store_, newest, warnings_);
}

TEST_F(RunDirectory, LeftoverTemporaryFilesAreNotCheckpoints) {
  write(1);
  write(2);
  // A complete file killed before its rename, and a half-written one.
  write_checkpoint(checkpoint("step-00000003.h5.tmp.4242"), kMeta, 0.15, synthetic_state(3, 3));
  std::ofstream(checkpoint("step-00000004.h5.tmp.77")) << "half a checkpoint";
  EXPECT_EQ(
      store_.list(),
      (std::vector<std::string>{checkpoint("step-00000002.h5"), checkpoint("step-00000001.h5")}));
  const std::optional<Checkpoint> loaded = store_.load_newest(kMeta.fingerprint, warnings_);
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->state.step, 2);
  EXPECT_TRUE(warnings_.empty());
  // The next checkpoint clears them away.
  write(5);
  EXPECT_FALSE(std::filesystem::exists(checkpoint("step-00000003.h5.tmp.4242")));
  EXPECT_FALSE(std::filesystem::exists(checkpoint("step-00000004.h5.tmp.77")));
}

TEST_F(RunDirectory, CheckpointOfAnotherCaseIsRefusedWithoutFallingBack) {
  CheckpointMeta other = kMeta;
  other.fingerprint = "fp-other";
  write(1);
  const std::string newest = write(2, other);
  try {
    store_.load_newest(kMeta.fingerprint, warnings_);
    ADD_FAILURE() << "a checkpoint of another case was loaded";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(newest), std::string::npos) << what;
    EXPECT_NE(what.find("another case"), std::string::npos) << what;
    EXPECT_NE(what.find("fp-other"), std::string::npos) << what;
    EXPECT_NE(what.find(kMeta.fingerprint), std::string::npos) << what;
  }
}

TEST_F(RunDirectory, NoReadableCheckpointIsAnErrorNamingThemAll) {
  const std::string older = write(1);
  const std::string newest = write(2);
  corrupt_dataset(older, "/flow/U");
  fs::resize_file(newest, 100);
  expect_runtime_error_naming([&] { store_.load_newest(kMeta.fingerprint, warnings_); }, older);
  expect_runtime_error_naming([&] { store_.load_newest(kMeta.fingerprint, warnings_); }, newest);
}

TEST_F(RunDirectory, ContinuingFromAnOlderGenerationDropsTheAbandonedNewerOne) {
  write(10);
  write(20);
  const std::string abandoned = write(30);
  corrupt_dataset(abandoned, "/flow/U");
  ASSERT_EQ(store_.load_newest(kMeta.fingerprint, warnings_)->state.step, 20);
  write(25);
  EXPECT_EQ(
      store_.list(),
      (std::vector<std::string>{checkpoint("step-00000025.h5"), checkpoint("step-00000020.h5")}));
}

TEST(HistoryCsv, HeaderIsExactlyTheDocumentedOne) {
  EXPECT_EQ(history_csv_header(),
            "tau,phi_deg,dphi_dtau,Cl,delta_deg,CL,CD,Cn,inner_cycles,inner_residual,"
            "breakdown_port_x,breakdown_starboard_x");
}

StepRecord plain_record() {
  StepRecord r;
  r.step = 3;
  r.tau = 0.5;
  r.phi_deg = -12.25;
  r.dphi_dtau = 0.125;
  r.Cl = -0.0625;
  r.delta_deg = 10.0;
  r.CL = 0.75;
  r.CD = 0.25;
  r.Cn = 0.001;
  r.inner_cycles = 37;
  r.inner_residual = 1e-7;
  r.inner_drop_orders = 3.5;
  r.breakdown_starboard_x = 0.8125;
  return r;
}

TEST(HistoryCsv, NoBreakdownIsAnEmptyField) {
  StepRecord r = plain_record();
  EXPECT_EQ(history_csv_row(r), "0.5,-12.25,0.125,-0.0625,10,0.75,0.25,0.001,37,1e-07,,0.8125");
  r.breakdown_starboard_x.reset();
  r.breakdown_port_x = 0.5;
  EXPECT_EQ(history_csv_row(r), "0.5,-12.25,0.125,-0.0625,10,0.75,0.25,0.001,37,1e-07,0.5,");
  r.breakdown_port_x.reset();
  EXPECT_EQ(history_csv_row(r), "0.5,-12.25,0.125,-0.0625,10,0.75,0.25,0.001,37,1e-07,,");
}

std::uint64_t parsed_bits(const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  EXPECT_EQ(*end, '\0') << text;
  return std::bit_cast<std::uint64_t>(value);
}

TEST(HistoryCsv, NumbersReadBackBitForBit) {
  std::mt19937_64 rng(19);
  std::vector<double> special = {0.1,
                                 -0.0,
                                 1.0 / 3.0,
                                 std::numeric_limits<double>::denorm_min(),
                                 std::numeric_limits<double>::max(),
                                 std::numeric_limits<double>::lowest(),
                                 std::numeric_limits<double>::epsilon()};
  for (int n = 0; n < 200; ++n) {
    StepRecord r = random_record(rng, n);
    if (n < static_cast<int>(special.size())) r.tau = special[n];
    const std::vector<double> expected = {
        r.tau, r.phi_deg, r.dphi_dtau, r.Cl, r.delta_deg, r.CL, r.CD, r.Cn};
    const std::vector<std::string> fields = split_csv_row(history_csv_row(r));
    ASSERT_EQ(fields.size(), 12u) << history_csv_row(r);
    for (std::size_t f = 0; f < expected.size(); ++f) {
      EXPECT_EQ(parsed_bits(fields[f]), std::bit_cast<std::uint64_t>(expected[f])) << fields[f];
    }
    EXPECT_EQ(fields[8], std::to_string(r.inner_cycles));
    EXPECT_EQ(parsed_bits(fields[9]), std::bit_cast<std::uint64_t>(r.inner_residual));
    EXPECT_EQ(fields[10].empty(), !r.breakdown_port_x.has_value());
    EXPECT_EQ(fields[11].empty(), !r.breakdown_starboard_x.has_value());
    if (r.breakdown_port_x) {
      EXPECT_EQ(parsed_bits(fields[10]), std::bit_cast<std::uint64_t>(*r.breakdown_port_x));
    }
  }
}

TEST(HistoryCsv, WholeFileIsTheHeaderAndTheRowsAndDependsOnTheNumbersOnly) {
  const ScratchDirectory dir;
  const std::vector<StepRecord> history = synthetic_state(5, 20).history;
  write_history_csv(dir.file("a.csv"), history);
  write_history_csv(dir.file("b.csv"), synthetic_state(5, 20).history);
  std::string expected = history_csv_header() + "\n";
  for (const StepRecord& r : history) expected += history_csv_row(r) + "\n";
  EXPECT_EQ(file_text(dir.file("a.csv")), expected);
  EXPECT_EQ(file_text(dir.file("b.csv")), expected);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 2);
}

TEST(HistoryCsv, AppenderWritesTheHeaderOnceAndFlushesEachRow) {
  const ScratchDirectory dir;
  const std::string path = dir.file("history.csv");
  const std::string header = history_csv_header() + "\n";
  StepRecord r0 = plain_record();
  StepRecord r1 = plain_record();
  r1.tau = 0.625;
  {
    HistoryCsvAppender appender(path);
    EXPECT_EQ(file_text(path), header);
    appender.append(r0);
    EXPECT_EQ(file_text(path), header + history_csv_row(r0) + "\n");
  }
  HistoryCsvAppender appender(path);
  appender.append(r1);
  EXPECT_EQ(file_text(path), header + history_csv_row(r0) + "\n" + history_csv_row(r1) + "\n");

  const std::string empty = dir.file("empty.csv");
  std::ofstream{empty};
  HistoryCsvAppender(empty).append(r0);
  EXPECT_EQ(file_text(empty), header + history_csv_row(r0) + "\n");
}

TEST(HistoryHdf5, RoundTripIsExact) {
  const ScratchDirectory dir;
  const SimulationState s = synthetic_state(6, 21);
  write_history_hdf5(dir.file("history.h5"), s.history);
  SimulationState read;
  read.history = read_history_hdf5(dir.file("history.h5"));
  EXPECT_TRUE(read.history == s.history);
  read.step = s.step;
  read.roll = s.roll;
  read.pose = s.pose;
  read.pose_prev = s.pose_prev;
  EXPECT_EQ(scalar_bits(read), scalar_bits(s));

  write_history_hdf5(dir.file("empty.h5"), {});
  EXPECT_TRUE(read_history_hdf5(dir.file("empty.h5")).empty());
}

TEST(HistoryHdf5, ColumnOfAnotherLengthIsReportedNamingIt) {
  const ScratchDirectory dir;
  const std::string path = dir.file("history.h5");
  write_history_hdf5(path, synthetic_state(3, 22).history);
  edit_file(path, [](hid_t file) { replace_dataset(file, "/history/Cn", {0.1, 0.2}); });
  expect_runtime_error_naming([&] { read_history_hdf5(path); }, path, "/history/Cn");
}

}  // namespace
}  // namespace rollsim::io
