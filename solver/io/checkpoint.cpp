// SPDX-License-Identifier: MIT
#include "io/checkpoint.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "io/atomic_file.hpp"
#include "io/hdf5_file.hpp"
#include "io/history_file.hpp"
#include "io/solution_hdf5.hpp"

namespace rollsim::io {
namespace {

namespace fs = std::filesystem;

// Which build wrote the file, for whoever resumes it: only the same build continues bit for bit.
const char* const kBuild = "rollsim " ROLLSIM_VERSION ", compiler " __VERSION__;

const char* const kRollComponents = "phi [rad], dphi/dtau [rad per unit tau], C_l";
const char* const kPoseComponents = "phi [rad], delta_deg";

void write_vector(Hdf5File& f,
                  const std::string& name,
                  const std::vector<double>& values,
                  const char* components) {
  f.write_dataset(name, {values.size()}, values.data());
  f.write_attribute(name, "components", std::string(components));
}

void require_length(const Hdf5File& f,
                    const std::string& name,
                    const std::vector<hsize_t>& shape,
                    hsize_t length) {
  if (shape != std::vector<hsize_t>{length}) {
    throw std::runtime_error(f.path() + ": " + name + " does not have the shape [" +
                             std::to_string(length) + "]");
  }
}

std::vector<double> read_vector(const Hdf5File& f, const std::string& name, hsize_t length) {
  std::vector<hsize_t> shape;
  std::vector<double> values = f.read_dataset(name, shape);
  require_length(f, name, shape, length);
  return values;
}

flow::GridPose read_pose(const Hdf5File& f, const std::string& name) {
  const std::vector<double> v = read_vector(f, name, 2);
  return {v[0], v[1]};
}

// The phi, rate and C_l of one roll level.
void read_roll_level(const Hdf5File& f,
                     const std::string& name,
                     dynamics::RollState& state,
                     double& cl) {
  const std::vector<double> v = read_vector(f, name, 3);
  state = {v[0], v[1]};
  cl = v[2];
}

// A checkpoint's file name: "step-" and the step in 8 digits or more, then ".h5". Anything else
// in the directory, the temporary files of an interrupted write among it, is not a checkpoint.
constexpr std::string_view kPrefix = "step-";
constexpr std::string_view kSuffix = ".h5";
constexpr std::size_t kStepDigits = 8;

std::string file_name(int step) {
  char digits[16];
  std::snprintf(digits, sizeof digits, "%0*d", static_cast<int>(kStepDigits), step);
  return std::string(kPrefix) + digits + std::string(kSuffix);
}

std::optional<long> step_of(std::string_view name) {
  if (name.size() < kPrefix.size() + kStepDigits + kSuffix.size() || !name.starts_with(kPrefix) ||
      !name.ends_with(kSuffix)) {
    return std::nullopt;
  }
  const std::string_view digits =
      name.substr(kPrefix.size(), name.size() - kPrefix.size() - kSuffix.size());
  if (!std::all_of(digits.begin(), digits.end(), [](char c) { return std::isdigit(c) != 0; })) {
    return std::nullopt;
  }
  long step = 0;
  const std::from_chars_result end = std::from_chars(digits.begin(), digits.end(), step);
  if (end.ec != std::errc() || end.ptr != digits.end()) return std::nullopt;
  return step;
}

struct Generation {
  long step;
  std::string path;
};

// Newest first.
std::vector<Generation> generations(const std::string& dir) {
  std::vector<Generation> found;
  if (!fs::exists(dir)) return found;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    const std::optional<long> step = step_of(entry.path().filename().string());
    if (step && entry.is_regular_file()) found.push_back({*step, entry.path().string()});
  }
  std::sort(found.begin(), found.end(), [](const Generation& a, const Generation& b) {
    return a.step > b.step;
  });
  return found;
}

}  // namespace

void write_checkpoint(const std::string& path,
                      const CheckpointMeta& meta,
                      double tau,
                      const flow::SimulationState& state) {
  write_hdf5_atomically(path, kCheckpointLayoutVersion, "rollsim checkpoint", [&](Hdf5File& f) {
    f.write_attribute("/", "fingerprint", meta.fingerprint);
    f.write_attribute("/", "run_id", meta.run_id);
    f.write_attribute("/", "step", static_cast<long>(state.step));
    f.write_attribute("/", "tau", tau);
    f.write_attribute("/", "case", meta.case_json);
    f.write_attribute("/", "build", std::string(kBuild));
    // A level-2 run has no flow; a level-3 run has no level n - 1 at the start.
    if (state.U.size() != 0) {
      f.create_group("/flow");
      write_cons_dataset(f, "/flow/U", state.U);
    }
    if (state.U_prev.size() != 0) write_cons_dataset(f, "/flow/U_prev", state.U_prev);
    const dynamics::RollHistory& roll = state.roll;
    f.create_group("/roll");
    write_vector(f, "/roll/state", {roll.state.phi, roll.state.rate, roll.cl}, kRollComponents);
    write_vector(f,
                 "/roll/state_prev",
                 {roll.state_prev.phi, roll.state_prev.rate, roll.cl_prev},
                 kRollComponents);
    const long has_prev = roll.has_prev ? 1 : 0;
    f.write_dataset("/roll/has_prev", {1}, &has_prev);
    f.create_group("/grid");
    write_vector(f, "/grid/pose", {state.pose.phi, state.pose.delta_deg}, kPoseComponents);
    write_vector(
        f, "/grid/pose_prev", {state.pose_prev.phi, state.pose_prev.delta_deg}, kPoseComponents);
    write_history_datasets(f, state.history);
    if (!state.branches.empty()) {
      f.create_group("/model");
      const std::vector<long> branches(state.branches.begin(), state.branches.end());
      f.write_dataset("/model/branches", {branches.size()}, branches.data());
    }
  });
}

Checkpoint read_checkpoint(const std::string& path) {
  const Hdf5File f = Hdf5File::open_read_only(path);
  f.require_layout_version("checkpoint", kCheckpointLayoutVersion);
  Checkpoint c;
  c.meta.case_json = f.read_string_attribute("/", "case");
  c.meta.fingerprint = f.read_string_attribute("/", "fingerprint");
  c.meta.run_id = f.read_string_attribute("/", "run_id");
  c.tau = f.read_double_attribute("/", "tau");
  flow::SimulationState& s = c.state;
  const long step = f.read_long_attribute("/", "step");
  if (step < 0 || step > std::numeric_limits<int>::max()) {
    throw std::runtime_error(path + ": /@step " + std::to_string(step) + " is not a step number");
  }
  s.step = static_cast<int>(step);

  const bool has_flow = f.has_object("/flow/U");
  if (has_flow) s.U = read_cons_dataset(f, "/flow/U");
  if (has_flow && s.step > 0) s.U_prev = read_cons_dataset(f, "/flow/U_prev");
  if (s.step > 0 &&
      (s.U_prev.ni() != s.U.ni() || s.U_prev.nj() != s.U.nj() || s.U_prev.nk() != s.U.nk())) {
    throw std::runtime_error(path + ": /flow/U_prev and /flow/U differ in shape");
  }

  dynamics::RollHistory& roll = s.roll;
  read_roll_level(f, "/roll/state", roll.state, roll.cl);
  read_roll_level(f, "/roll/state_prev", roll.state_prev, roll.cl_prev);
  std::vector<hsize_t> shape;
  const std::vector<long> has_prev = f.read_long_dataset("/roll/has_prev", shape);
  require_length(f, "/roll/has_prev", shape, 1);
  if (has_prev[0] != 0 && has_prev[0] != 1) {
    throw std::runtime_error(path + ": /roll/has_prev is neither 0 nor 1");
  }
  roll.has_prev = has_prev[0] == 1;

  s.pose = read_pose(f, "/grid/pose");
  s.pose_prev = read_pose(f, "/grid/pose_prev");
  s.history = read_history_datasets(f);
  if (f.has_object("/model/branches")) {
    const std::vector<long> branches = f.read_long_dataset("/model/branches", shape);
    for (long b : branches) {
      if (b != 0 && b != 1)
        throw std::runtime_error(path + ": /model/branches holds " + std::to_string(b) +
                                 ", neither 0 nor 1");
      s.branches.push_back(static_cast<int>(b));
    }
  }
  return c;
}

CheckpointStore::CheckpointStore(std::string run_dir)
    : dir_((fs::path(std::move(run_dir)) / "checkpoints").string()) {}

std::string CheckpointStore::write(const CheckpointMeta& meta,
                                   double tau,
                                   const flow::SimulationState& state) {
  if (state.step < 0) throw std::invalid_argument("checkpoint of a negative step");
  // A new directory's own entry must survive a crash too, or the first checkpoint could vanish.
  if (fs::create_directories(dir_)) fsync_directory(fs::path(dir_).parent_path().string());
  const std::string path = (fs::path(dir_) / file_name(state.step)).string();
  write_checkpoint(path, meta, tau, state);
  bool kept_older = false;
  for (const Generation& g : generations(dir_)) {
    if (g.step == state.step) continue;
    if (g.step < state.step && !kept_older) {
      kept_older = true;
      continue;
    }
    fs::remove(g.path);
  }
  // Temporary files of writes that a kill interrupted: a run directory has one writer, so any
  // temporary file but the one just renamed away is such a leftover.
  std::error_code ignored;
  for (const fs::directory_entry& e : fs::directory_iterator(dir_, ignored)) {
    if (e.path().filename().string().find(".tmp.") != std::string::npos)
      fs::remove(e.path(), ignored);
  }
  return path;
}

std::vector<std::string> CheckpointStore::list() const {
  std::vector<std::string> paths;
  for (Generation& g : generations(dir_)) paths.push_back(std::move(g.path));
  return paths;
}

std::optional<Checkpoint> CheckpointStore::load_newest(const std::string& expected_fingerprint,
                                                       std::vector<std::string>& warnings) const {
  const std::vector<std::string> paths = list();
  if (paths.empty()) return std::nullopt;
  std::string errors;
  for (const std::string& path : paths) {
    std::optional<Checkpoint> c;
    try {
      c = read_checkpoint(path);
    } catch (const std::runtime_error& e) {
      // The error names the file; the next older generation is the fallback.
      warnings.push_back(std::string("checkpoint skipped: ") + e.what());
      errors += std::string(errors.empty() ? "" : "; ") + e.what();
      continue;
    }
    if (c->meta.fingerprint != expected_fingerprint) {
      throw std::runtime_error(path + ": the checkpoint belongs to another case (fingerprint " +
                               c->meta.fingerprint + ", this case " + expected_fingerprint +
                               "); use a new --dir or the case it was made with");
    }
    return c;
  }
  throw std::runtime_error(dir_ + ": none of the " + std::to_string(paths.size()) +
                           " checkpoints can be read: " + errors);
}

}  // namespace rollsim::io
