// SPDX-License-Identifier: MIT
#include "run/run_loop.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <utility>
#include <vector>

#include "case/case_json.hpp"
#include "flow/forces.hpp"
#include "flow/simulation.hpp"
#include "io/flow_vts.hpp"
#include "io/pvd_collection.hpp"
#include "io/solution_hdf5.hpp"
#include "io/vtk_writer.hpp"
#include "run/input_error.hpp"
#include "run/level2_run.hpp"
#include "run/steady_restart.hpp"

namespace rollsim::run {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The coupled CFD (flow::Simulation) as a stepped run.
class Level3Run final : public SteppedRun {
 public:
  explicit Level3Run(flow::Simulation sim) : sim_(std::move(sim)) {}

  const flow::StepRecord& physical_step() override { return sim_.physical_step(); }
  const flow::SimulationState& state() const override { return sim_.state(); }
  const CaseSpec& spec() const override { return sim_.spec(); }
  int steps_total() const override { return sim_.steps_total(); }

  std::string describe() const override {
    const grid::CoGridTopology& t = sim_.topology();
    char line[160];
    std::snprintf(line,
                  sizeof line,
                  "level 3, %s grid %d x %d x %d cells",
                  spec().grid.preset.c_str(),
                  t.ni,
                  t.nj,
                  t.nk);
    return line;
  }

  void write_snapshot(const std::string& dir) const override {
    const flow::FlowLevel& L = sim_.finest();
    const Array3<double> cp =
        flow::surface_pressure_coefficient(L.block, L.bc, L.W, L.gas, L.free_stream.p());
    const std::string snapshots = dir + "/snapshots/";
    std::filesystem::create_directories(snapshots);
    io::write_vtk_surface(
        snapshots + snapshot_name("surface_cp", "vtk"), sim_.body_nodes(), sim_.topology(), &cp);
    const std::string volume = snapshot_name("solution", "vts");
    io::write_flow_vts(snapshots + volume, L);
    io::add_to_pvd(snapshots + "solution.pvd", {tau(), volume});
  }

  bool write_steady_solution(const std::string& path) const override {
    if (state().step != 0) {
      throw std::logic_error("write_steady_solution: the run is at step " +
                             std::to_string(state().step) + ", past its steady start");
    }
    // The steady case Simulation::start solved: the initial attitude and deflection.
    const flow::StepRecord& start = state().history.front();
    CaseSpec steady = spec();
    steady.steady.phi_deg = start.phi_deg;
    steady.steady.delta_deg = start.delta_deg;
    io::write_solution_hdf5(path,
                            {to_json(steady).dump(),
                             case_fingerprint(steady),
                             start.inner_cycles,
                             start.inner_drop_orders,
                             sim_.body_nodes(),
                             sim_.body_state()});
    return true;
  }

  nlohmann::json cost_figures() const override {
    const flow::StepCosts& c = sim_.costs();
    const double cells = static_cast<double>(sim_.state().U.size());
    return {
        {"inner_cycles_per_step", c.steps > 0 ? double(c.inner_cycles) / c.steps : 0.0},
        {"extrapolated_starts", c.extrapolated_starts},
        {"us_per_cell_step", c.steps > 0 ? 1e6 * c.step_s / c.steps / cells : 0.0},
        {"grid_motion_share", c.step_s > 0.0 ? c.grid_motion_s / c.step_s : 0.0},
        {"forces_share", c.step_s > 0.0 ? c.forces_s / c.step_s : 0.0},
    };
  }

 private:
  // PREFIX_tau_<tau>.EXTENSION: one file per snapshot step, the same when a resumed run
  // writes it again.
  std::string snapshot_name(const char* prefix, const char* extension) const {
    char name[64];
    std::snprintf(name, sizeof name, "%s_tau_%08.3f.%s", prefix, tau(), extension);
    return name;
  }

  flow::Simulation sim_;
};

[[noreturn]] void refuse_database() {
  throw std::invalid_argument(
      "model.engine: 'database' builds a coefficient table, it is not a run in time (rollsim "
      "database builds one)");
}

}  // namespace

std::unique_ptr<SteppedRun> start_run(
    const CaseSpec& spec, const std::function<void(const flow::CycleRecord&)>& steady_progress) {
  switch (spec.model.engine) {
    case EngineKind::kLevel3: {
      std::optional<Array3<Cons>> steady_start;
      if (std::optional<io::SolutionFile> file = read_steady_restart(spec.steady)) {
        steady_start = std::move(file->U);
      }
      try {
        return std::make_unique<Level3Run>(
            flow::Simulation::start(spec, steady_start, steady_progress));
      } catch (const std::invalid_argument& e) {
        // The start checks the restart against the case's grid (its message names the key).
        if (!steady_start) throw;
        throw InputError(e.what());
      }
    }
    case EngineKind::kLevel2:
    case EngineKind::kLevel2Hysteresis:
      return std::make_unique<Level2Run>(spec);
    case EngineKind::kDatabase:
      refuse_database();
  }
  throw std::invalid_argument("model.engine: unknown engine");
}

std::unique_ptr<SteppedRun> resume_run(const CaseSpec& spec, flow::SimulationState state) {
  switch (spec.model.engine) {
    case EngineKind::kLevel3:
      return std::make_unique<Level3Run>(flow::Simulation::resume(spec, std::move(state)));
    case EngineKind::kLevel2:
    case EngineKind::kLevel2Hysteresis:
      return std::make_unique<Level2Run>(spec, std::move(state));
    case EngineKind::kDatabase:
      refuse_database();
  }
  throw std::invalid_argument("model.engine: unknown engine");
}

LoopResult run_steps(SteppedRun& run,
                     io::CheckpointStore& store,
                     const io::CheckpointMeta& meta,
                     const std::string& dir,
                     std::optional<int> checkpointed_step,
                     const LoopHooks& hooks) {
  LoopResult result;
  const auto abandon = [&] { return hooks.abandon_requested && hooks.abandon_requested(); };
  const auto checkpoint = [&] {
    if (checkpointed_step == run.state().step || abandon()) return;
    checkpointed_step = run.state().step;
    const auto start = std::chrono::steady_clock::now();
    const std::string path = store.write(meta, run.tau(), run.state());
    const CheckpointWritten written{path, run.state().step, run.tau(), seconds_since(start)};
    result.checkpoint_s += written.seconds;
    ++result.checkpoints;
    if (hooks.checkpoint_written) hooks.checkpoint_written(written);
  };
  const auto stop = [&] { return hooks.stop_requested && hooks.stop_requested(); };

  checkpoint();
  const CaseSpec& spec = run.spec();
  const double dtau = spec.time.dtau;
  while (!run.finished() && !stop() && !abandon()) {
    const flow::StepRecord& r = run.physical_step();
    if (hooks.step_done) hooks.step_done(r);
    for (double s : spec.output.snapshot_tau) {
      if (s > r.tau - 0.5 * dtau && s <= r.tau + 0.5 * dtau) run.write_snapshot(dir);
    }
    if (r.step % spec.output.checkpoint_every == 0 || run.finished()) checkpoint();
  }
  result.finished = run.finished();
  checkpoint();  // a stopped run continues from where it stopped
  return result;
}

}  // namespace rollsim::run
