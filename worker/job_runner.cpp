// SPDX-License-Identifier: MIT
#include "job_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include "case/case_json.hpp"
#include "flow/diverged.hpp"
#include "heartbeat.hpp"
#include "io/checkpoint.hpp"
#include "io/sha256.hpp"
#include "run/input_error.hpp"
#include "run/run_loop.hpp"
#include "store/outcome_rows.hpp"
#include "verified_checkpoint.hpp"

namespace rollsim::worker {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

}  // namespace

void WorkerSettings::validate() const {
  if (data_dir.empty()) throw std::invalid_argument("data_dir: must be given");
  if (!(heartbeat_s > 0.0)) throw std::invalid_argument("heartbeat_s: must be positive");
  if (!(poll_s > 0.0)) throw std::invalid_argument("poll_s: must be positive");
  if (!(report_every_s >= 0.0)) throw std::invalid_argument("report_every_s: must be >= 0");
  if (exit_when_idle_s && !(*exit_when_idle_s >= 0.0 && std::isfinite(*exit_when_idle_s))) {
    throw std::invalid_argument("exit_when_idle_s: must be a finite number >= 0");
  }
}

JobRunner::JobRunner(WorkerSettings settings,
                     std::function<std::unique_ptr<RunBackend>()> connect,
                     const volatile std::sig_atomic_t& stop_signal)
    : settings_(std::move(settings)), connect_(std::move(connect)), stop_signal_(stop_signal) {
  settings_.validate();
}

int JobRunner::serve() {
  backend_ = connect_();
  // Since the last run ended, or the start; a failed claim counts as idle too, so that a job
  // whose server has gone away ends.
  Clock::time_point idle_since = Clock::now();
  while (!stopping()) {
    std::optional<server::Claim> claim;
    try {
      claim = backend_->claim(settings_.name);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "worker: claim failed: %s\n", e.what());
    }
    if (claim) {
      try {
        run_claimed(*claim);
      } catch (const std::exception& e) {
        // The service could not be told how the run ended (it is unreachable): its lease runs
        // out and the run goes back to the queue; this worker goes on claiming.
        std::fprintf(stderr,
                     "worker: run %lld: %s\n",
                     static_cast<long long>(claim->lease.run_id),
                     e.what());
      }
      idle_since = Clock::now();
      continue;
    }
    double wait_s = settings_.poll_s;
    if (settings_.exit_when_idle_s) {
      const double left_s = *settings_.exit_when_idle_s - seconds_since(idle_since);
      if (left_s <= 0.0) {
        std::printf("worker: no run to claim for %g s (--exit-when-idle): exiting\n",
                    *settings_.exit_when_idle_s);
        std::fflush(stdout);
        break;
      }
      // The last claim comes when the idle time is up, not up to a poll interval later.
      wait_s = std::min(wait_s, left_s);
    }
    const Clock::time_point polled = Clock::now();
    while (!stopping() && seconds_since(polled) < wait_s) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  return 0;
}

RunEnd JobRunner::run_claimed(const server::Claim& claim) {
  const server::Lease& lease = claim.lease;
  const long long id = lease.run_id;
  CaseSpec spec;
  try {
    spec = parse_case_text(claim.case_json);
  } catch (const std::exception& e) {
    backend_->fail_run(lease, std::string("case: ") + e.what());
    return RunEnd::kFailed;
  }
  if (claim.engine != engine_name(spec.model.engine)) {
    backend_->fail_run(lease,
                       "the run's engine '" + claim.engine + "' is not its case's model.engine '" +
                           std::string(engine_name(spec.model.engine)) + "'");
    return RunEnd::kFailed;
  }
  const std::string fingerprint = run_fingerprint(spec);
  if (claim.fingerprint != fingerprint) {
    backend_->fail_run(lease,
                       "the run's fingerprint " + claim.fingerprint + " is not this build's " +
                           fingerprint + " for its case (another model version)");
    return RunEnd::kFailed;
  }

  if (spec.model.engine == EngineKind::kDatabase) return run_database(claim, spec, fingerprint);

  Heartbeat heartbeat(connect_(), lease, settings_.heartbeat_s);
  std::unique_ptr<run::SteppedRun> sim;
  std::vector<flow::StepRecord> pending;  // rows not yet in the store
  try {
    const std::string dir = settings_.data_dir + "/runs/" + std::to_string(id);
    std::filesystem::create_directories(dir);
    io::CheckpointStore store(dir);
    std::optional<io::Checkpoint> resumed =
        newest_verified(*backend_, lease, dir, fingerprint, io::read_checkpoint);
    const std::optional<int> resumed_step =
        resumed ? std::optional(resumed->state.step) : std::nullopt;
    // The stored history is exactly what the run continues from.
    if (!backend_->discard_after(lease, resumed_step.value_or(-1))) return RunEnd::kLeaseLost;
    if (resumed) {
      std::printf(
          "worker: run %lld resumes at step %d (tau %g)\n", id, *resumed_step, resumed->tau);
      sim = run::resume_run(spec, std::move(resumed->state));
    } else {
      CaseSpec start = spec;
      start.steady.restart = backend_->fetch_steady_solution(lease, spec.steady, dir);
      sim = run::start_run(start, {});
      std::printf(
          "worker: run %lld starts (%s: %s)\n", id, spec.name.c_str(), sim->describe().c_str());
      pending = sim->state().history;
      // The steady start, kept for later studies to start from (steady.restart_from).
      const std::string steady = std::filesystem::absolute(dir + "/steady.h5").string();
      if (sim->write_steady_solution(steady) &&
          !backend_->store_steady_solution(lease, steady, io::sha256_file_hex(steady))) {
        return RunEnd::kLeaseLost;
      }
    }
    std::fflush(stdout);

    const io::CheckpointMeta meta{claim.case_json, fingerprint, std::to_string(id)};
    const int first_step = sim->state().step;
    const Clock::time_point started = Clock::now();
    Clock::time_point last_report = started;
    const auto eta = [&]() -> std::optional<double> {
      const int done = sim->state().step - first_step;
      if (done <= 0) return std::nullopt;
      return seconds_since(started) / done * (sim->steps_total() - sim->state().step);
    };
    const auto send = [&](std::optional<server::CheckpointRow> checkpoint) {
      server::ProgressReport report{std::move(pending), {}, std::move(checkpoint), {}, eta()};
      pending.clear();
      if (report.checkpoint) {
        for (const std::string& path : store.list()) {
          report.checkpoint_steps_on_disk.push_back(step_of_checkpoint(path));
        }
      }
      if (!backend_->report(lease, report)) heartbeat.mark_lost();
      last_report = Clock::now();
      const flow::StepRecord& r = sim->state().history.back();
      std::printf(
          "worker: run %lld step %d/%d tau %.2f phi %+.3f deg Cl %+.4e inner %d%s\n",
          id,
          r.step,
          sim->steps_total(),
          r.tau,
          r.phi_deg,
          r.Cl,
          r.inner_cycles,
          report.eta_s ? (", ~" + std::to_string(int(*report.eta_s)) + " s left").c_str() : "");
      std::fflush(stdout);
    };

    run::LoopHooks hooks;
    hooks.step_done = [&](const flow::StepRecord& r) {
      pending.push_back(r);
      if (seconds_since(last_report) >= settings_.report_every_s) send(std::nullopt);
    };
    hooks.checkpoint_written = [&](const run::CheckpointWritten& c) {
      const auto bytes = static_cast<std::int64_t>(std::filesystem::file_size(c.path));
      const std::string sha256 = io::sha256_file_hex(c.path);
      const std::optional<std::string> path =
          backend_->upload_checkpoint(lease, c.path, c.step, sha256);
      if (!path) {
        heartbeat.mark_lost();
        return;
      }
      send(server::CheckpointRow{c.step, c.tau, *path, sha256, bytes, 0.0});
    };
    hooks.stop_requested = [&] { return stopping(); };
    hooks.abandon_requested = [&] { return heartbeat.lost(); };
    const run::LoopResult loop = run::run_steps(*sim, store, meta, dir, resumed_step, hooks);

    if (heartbeat.lost()) {
      std::printf("worker: run %lld: the lease is gone, stopping without writing\n", id);
      return RunEnd::kLeaseLost;
    }
    if (!loop.finished) {
      backend_->release(lease);
      std::printf("worker: run %lld released at step %d\n", id, sim->state().step);
      return RunEnd::kReleased;
    }
    if (!backend_->complete(lease,
                            server::classify_history(spec, sim->state().history, std::nullopt))) {
      return RunEnd::kLeaseLost;
    }
    std::printf("worker: run %lld succeeded\n", id);
    return RunEnd::kSucceeded;
  } catch (const flow::Diverged& e) {
    // The flow diverged: that is this case's result, with the history up to the failed step.
    std::vector<flow::StepRecord> history;
    if (sim) history = sim->state().history;
    server::ProgressReport report;
    report.rows = std::move(pending);
    std::fprintf(stderr, "worker: run %lld: %s\n", id, e.what());
    if (!backend_->report(lease, report) ||
        !backend_->complete(lease,
                            server::classify_history(spec, history, std::string(e.what())))) {
      return RunEnd::kLeaseLost;
    }
    return RunEnd::kSucceeded;
  } catch (const run::InputError& e) {
    // Another attempt would read the same file: the run fails, spending no retries.
    std::fprintf(stderr, "worker: run %lld: %s\n", id, e.what());
    backend_->fail_run(lease, std::string("input: ") + e.what());
    return RunEnd::kFailed;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "worker: run %lld: %s\n", id, e.what());
    backend_->fail_attempt(lease, e.what());
    return RunEnd::kRetry;
  }
}

}  // namespace rollsim::worker
