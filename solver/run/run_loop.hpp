// SPDX-License-Identifier: MIT
// The loop every run goes through, whoever drives it (`rollsim run`, a service worker) and
// whichever engine computes it (the coupled CFD, the level-2 model): the start from the initial
// attitude or from a checkpoint, physical steps to the end or until a stop is requested,
// checkpoints at the case's cadence, at the end and when stopped, and the surface C_p and
// volume snapshots. What the driver does with each row and each checkpoint (a CSV file, rows in
// the study database) it does in the hooks.
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "case/case.hpp"
#include "flow/simulation_state.hpp"
#include "flow/steady.hpp"
#include "io/checkpoint.hpp"

namespace rollsim::run {

// A run of one engine, one physical step at a time; its state is what a checkpoint holds.
class SteppedRun {
 public:
  virtual ~SteppedRun() = default;
  // Step n + 1; returns its history row.
  virtual const flow::StepRecord& physical_step() = 0;
  virtual const flow::SimulationState& state() const = 0;
  virtual const CaseSpec& spec() const = 0;
  virtual int steps_total() const = 0;
  // What computes it, in one line for logs ("coarse grid 33 x 33 x 17 cells", ...).
  virtual std::string describe() const = 0;
  // The surface C_p at the current step as DIR/snapshots/surface_cp_tau_<tau>.vtk and the flow
  // as DIR/snapshots/solution_tau_<tau>.vts, listed with its tau in the time series
  // DIR/snapshots/solution.pvd; an engine without a flow field writes nothing.
  virtual void write_snapshot(const std::string& dir) const = 0;
  // The engine's cost figures for a run summary (per cell and step, shares), {} if none.
  virtual nlohmann::json cost_figures() const = 0;
  // At step 0: the steady start as a solution file (io/solution_hdf5) that a later run's
  // steady.restart may name; false, writing nothing, for an engine without a flow field.
  virtual bool write_steady_solution(const std::string& path) const = 0;

  bool finished() const { return state().step >= steps_total(); }
  double tau() const { return state().step * spec().time.dtau; }
};

// The run of the case's engine (model.engine) from its initial attitude: level 3 from the
// steady solution there (started from steady.restart when the case names one; steady_progress
// sees its cycles), level 2 from rest at motion.phi0_deg. Throws std::invalid_argument for the
// database engine, which is not a run in time.
std::unique_ptr<SteppedRun> start_run(
    const CaseSpec& spec, const std::function<void(const flow::CycleRecord&)>& steady_progress);
// The same run continued from a checkpoint's state.
std::unique_ptr<SteppedRun> resume_run(const CaseSpec& spec, flow::SimulationState state);

// A checkpoint file that is in place (written, fsynced, renamed).
struct CheckpointWritten {
  std::string path;
  int step = 0;
  double tau = 0.0;
  double seconds = 0.0;  // to write it
};

struct LoopHooks {
  std::function<void(const flow::StepRecord&)> step_done;            // every physical step
  std::function<void(const CheckpointWritten&)> checkpoint_written;  // after each checkpoint
  std::function<bool()> stop_requested;                              // polled between steps
  // Stop at once, writing nothing more: the run belongs to someone else now (a lost lease).
  std::function<bool()> abandon_requested;
};

struct LoopResult {
  bool finished = false;  // reached time.tau_end (else stopped or abandoned on request)
  int checkpoints = 0;
  double checkpoint_s = 0.0;
};

// Steps `run` until it is finished or hooks.stop_requested() is true, the checkpoints going to
// `store`. `checkpointed_step` is the step whose checkpoint already exists (a resumed run's),
// so that it is not written again; any other current step is checkpointed first (the steady
// start is worth keeping). Snapshots go to DIR/snapshots.
LoopResult run_steps(SteppedRun& run,
                     io::CheckpointStore& store,
                     const io::CheckpointMeta& meta,
                     const std::string& dir,
                     std::optional<int> checkpointed_step,
                     const LoopHooks& hooks);

}  // namespace rollsim::run
