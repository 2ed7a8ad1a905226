// SPDX-License-Identifier: MIT
#include "app/run_command.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/case_file.hpp"
#include "case/case_json.hpp"
#include "flow/simulation_state.hpp"
#include "io/checkpoint.hpp"
#include "io/history_file.hpp"
#include "run/run_loop.hpp"

namespace rollsim::app {
namespace {

struct RunOptions {
  std::string case_file;
  std::string dir;
  bool resume = false;
  std::string run_id;
  std::vector<std::string> overrides;
};

volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void request_stop(int signal) { g_stop_signal = signal; }

class Clock {
 public:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

nlohmann::json optional_x(const std::optional<double>& x) {
  return x ? nlohmann::json(*x) : nlohmann::json(nullptr);
}

// The run so far as the terminal shows it.
void print_progress(const flow::StepRecord& r, int steps_total, double wall_s, double eta_s) {
  std::printf(
      "step %5d/%d  tau %7.2f  phi %+8.3f deg  Cl %+.4e  delta %+6.2f  inner %2d (%.2f orders)  "
      "%.0f s, ~%.0f s left\n",
      r.step,
      steps_total,
      r.tau,
      r.phi_deg,
      r.Cl,
      r.delta_deg,
      r.inner_cycles,
      r.inner_drop_orders,
      wall_s,
      eta_s);
  std::fflush(stdout);
}

// The steady start, or the newest usable checkpoint of the directory.
std::unique_ptr<run::SteppedRun> start_or_resume(const CaseSpec& spec,
                                                 const RunOptions& o,
                                                 const io::CheckpointStore& store,
                                                 std::optional<int>& resumed_from) {
  if (o.resume) {
    std::vector<std::string> warnings;
    std::optional<io::Checkpoint> c = store.load_newest(run_fingerprint(spec), warnings);
    for (const std::string& w : warnings) std::fprintf(stderr, "run: warning: %s\n", w.c_str());
    if (c) {
      resumed_from = c->state.step;
      std::printf("run: resuming at step %d (tau %g)\n", c->state.step, c->tau);
      return run::resume_run(spec, std::move(c->state));
    }
    std::printf("run: no checkpoint in %s, starting\n", o.dir.c_str());
  } else if (!store.list().empty()) {
    throw std::runtime_error(o.dir +
                             " already holds checkpoints of a run: use --resume, or "
                             "another --dir");
  }
  const int every = std::max(1, spec.output.progress_every * 10);
  return run::start_run(spec, [&](const flow::CycleRecord& r) {
    if (r.cycle % every != 0 && r.cycle != 1) return;
    std::printf("steady start: cycle %4d/%d  residual %.3e  Cl %+.4e\n",
                r.cycle,
                spec.steady.max_cycles,
                r.residual,
                r.Cl);
    std::fflush(stdout);
  });
}

int run(const RunOptions& o) {
  const Clock clock;
  nlohmann::json j = read_case_json(o.case_file);
  apply_overrides(j, o.overrides);
  const CaseSpec spec = parse_case(j);
  std::filesystem::create_directories(o.dir);
  io::CheckpointStore store(o.dir);
  const io::CheckpointMeta meta{to_json(spec).dump(), run_fingerprint(spec), o.run_id};

  // A signal during the steady start stops the run after the start's checkpoint.
  std::signal(SIGTERM, request_stop);
  std::signal(SIGINT, request_stop);
  std::optional<int> resumed_from;
  const std::unique_ptr<run::SteppedRun> started = start_or_resume(spec, o, store, resumed_from);
  run::SteppedRun& sim = *started;
  const std::string csv = o.dir + "/history.csv";
  // The history file is exactly the checkpoint's rows: rows written after it are dropped.
  io::write_history_csv(csv, sim.state().history);
  io::HistoryCsvAppender history(csv);
  std::printf("run: %s, %s, %d steps of dtau %g to tau %g, %d threads\n",
              spec.name.c_str(),
              sim.describe().c_str(),
              sim.steps_total(),
              spec.time.dtau,
              spec.time.tau_end,
              omp_get_max_threads());
  std::fflush(stdout);

  std::optional<double> first_checkpoint_s;
  const int first_step = sim.state().step;
  const Clock stepping;
  run::LoopHooks hooks;
  hooks.step_done = [&](const flow::StepRecord& r) {
    history.append(r);
    const bool last_step = r.step == sim.steps_total();
    if (r.step % spec.output.progress_every == 0 || last_step) {
      const double per_step = stepping.seconds() / (r.step - first_step);
      print_progress(
          r, sim.steps_total(), clock.seconds(), per_step * (sim.steps_total() - r.step));
    }
  };
  hooks.checkpoint_written = [&](const run::CheckpointWritten&) {
    if (!first_checkpoint_s) first_checkpoint_s = clock.seconds();
  };
  hooks.stop_requested = [] { return g_stop_signal != 0; };
  const run::LoopResult loop = run::run_steps(sim, store, meta, o.dir, resumed_from, hooks);
  const bool stopped = !loop.finished;
  if (stopped) {
    std::printf("run: stopped by signal %d at step %d; --resume continues\n",
                static_cast<int>(g_stop_signal),
                sim.state().step);
  } else {
    io::write_history_hdf5(o.dir + "/history.h5", sim.state().history);
  }

  const flow::StepRecord& last = sim.state().history.back();
  // From the history, so that a resumed run counts the steps before its checkpoint too.
  const int at_limit =
      flow::steps_at_inner_max_cycles(sim.state().history, spec.time.inner_max_cycles);
  if (at_limit > 0) {
    std::fprintf(stderr,
                 "run: warning: %d of %d steps used all %d inner cycles (time.inner_max_cycles) "
                 "and may have stopped short of time.inner_residual_drop; their inner_residual "
                 "is in history.csv\n",
                 at_limit,
                 last.step,
                 spec.time.inner_max_cycles);
  }
  const double wall = clock.seconds();
  nlohmann::json summary = {
      {"case", spec.name},
      {"run_fingerprint", run_fingerprint(spec)},
      {"steps", last.step},
      {"tau", last.tau},
      {"phi_deg", last.phi_deg},
      {"dphi_dtau", last.dphi_dtau},
      {"Cl", last.Cl},
      {"delta_deg", last.delta_deg},
      {"breakdown_port_x", optional_x(last.breakdown_port_x)},
      {"breakdown_starboard_x", optional_x(last.breakdown_starboard_x)},
      {"finished", !stopped},
      {"resumed_from_step", resumed_from ? nlohmann::json(*resumed_from) : nlohmann::json()},
      {"checkpoints", loop.checkpoints},
      {"steps_at_inner_max_cycles", at_limit},
      {"checkpoint_s", loop.checkpoint_s},
      {"checkpoint_share", wall > 0.0 ? loop.checkpoint_s / wall : 0.0},
      {"first_checkpoint_s", first_checkpoint_s ? nlohmann::json(*first_checkpoint_s) : nullptr},
      {"threads", omp_get_max_threads()},
      {"wall_s", wall},
      {"dir", o.dir},
  };
  summary.update(sim.cost_figures());
  summary["engine"] = engine_name(spec.model.engine);
  std::cout << summary.dump() << std::endl;
  return stopped ? 128 + static_cast<int>(g_stop_signal) : 0;
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto options = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand(
      "run", "Run a coupled free-to-roll simulation, with history and checkpoints in --dir");
  cmd->add_option("case", options->case_file, "case file (JSON); defaults when omitted")
      ->check(CLI::ExistingFile);
  cmd->add_option("--dir", options->dir, "run directory: history.csv, checkpoints/, snapshots/")
      ->required();
  cmd->add_flag("--resume", options->resume, "continue from the newest usable checkpoint");
  cmd->add_option("--run-id", options->run_id, "identifier stored in the checkpoints");
  cmd->add_option("--set", options->overrides, "override a case value: path=value (repeatable)");
  cmd->callback([options] {
    const int code = run(*options);
    if (code != 0) throw CLI::RuntimeError(code);
  });
}

}  // namespace rollsim::app
