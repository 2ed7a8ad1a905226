// SPDX-License-Identifier: MIT
// Checkpoints of a coupled run (service.md, "Checkpoints"): the whole flow::SimulationState at
// the end of a physical step as HDF5, so that a run resumed from one continues bit for bit, and
// the store of a run directory that keeps two generations and falls back to the older one when
// the newer cannot be read. Readable with h5py or h5dump alone.
//
//   attributes of /: layout_version, kind, fingerprint, run_id, step, tau, case (JSON), build
//   /flow/U, /flow/U_prev        float64 [nk][nj][ni][5]; no U_prev at step 0, no /flow at level 2
//   /roll/state, /roll/state_prev  float64 [3]: phi [rad], dphi/dtau, C_l at levels n, n - 1
//   /roll/has_prev               int64 [1]: 1 if level n - 1 exists
//   /grid/pose, /grid/pose_prev  float64 [2]: phi [rad], delta_deg at levels n, n - 1
//   /history/<field>             the history so far (layout in history_file.hpp)
//   /model/branches              int64 [loops]: the level-2 hysteresis relays (0 up, 1 down)
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "flow/simulation_state.hpp"

namespace rollsim::io {

inline constexpr long kCheckpointLayoutVersion = 1;

struct CheckpointMeta {
  std::string case_json;    // the resolved case
  std::string fingerprint;  // of the case: a checkpoint resumes only the case it was made with
  std::string run_id;

  bool operator==(const CheckpointMeta&) const = default;
};

struct Checkpoint {
  CheckpointMeta meta;
  double tau = 0.0;  // state.step * dtau, as the run computed it
  flow::SimulationState state;
};

// Written atomically (temporary file, fsync, rename, fsync of the directory).
void write_checkpoint(const std::string& path,
                      const CheckpointMeta& meta,
                      double tau,
                      const flow::SimulationState& state);

// Bit for bit what was written. Throws std::runtime_error naming the file and the item that is
// missing, inconsistent or damaged (a Fletcher32 mismatch fails the read of a dataset).
Checkpoint read_checkpoint(const std::string& path);

// The checkpoints of a run directory: DIR/checkpoints/step-<step, 8 digits or more>.h5.
class CheckpointStore {
 public:
  explicit CheckpointStore(std::string run_dir);

  // Writes the checkpoint of state.step, returns its path, then keeps only it and the newest
  // older one: files of later steps belong to a continuation that was abandoned for an older
  // generation (the newer could not be read) and go too.
  std::string write(const CheckpointMeta& meta, double tau, const flow::SimulationState& state);

  // The checkpoint files, newest (highest step) first; temporary files of an interrupted write
  // are not among them.
  std::vector<std::string> list() const;

  // The newest readable checkpoint, or nullopt if there is none at all. An unreadable one is
  // skipped with a warning naming the file and the error. Throws std::runtime_error if a
  // readable one belongs to another case (its fingerprint differs: no fall back past it) or if
  // none can be read.
  std::optional<Checkpoint> load_newest(const std::string& expected_fingerprint,
                                        std::vector<std::string>& warnings) const;

 private:
  std::string dir_;  // DIR/checkpoints
};

}  // namespace rollsim::io
