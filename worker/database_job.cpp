// SPDX-License-Identifier: MIT
// A database run in the service: the steady points of the sweeps and the roll damping, one item
// at a time; after each, a checkpoint of the builder (two generations kept) and a report with
// the item's point, so that a killed worker loses at most the item in progress.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "flow/aero_database.hpp"
#include "flow/diverged.hpp"
#include "heartbeat.hpp"
#include "io/aero_database_hdf5.hpp"
#include "io/sha256.hpp"
#include "job_runner.hpp"
#include "verified_checkpoint.hpp"

namespace rollsim::worker {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Keeps the newest two checkpoint files of DIR/checkpoints; returns the steps kept.
std::vector<int> keep_two_generations(const io::CheckpointStore& store) {
  std::vector<int> kept;
  for (const std::string& path : store.list()) {
    if (kept.size() < 2) {
      kept.push_back(step_of_checkpoint(path));
    } else {
      std::filesystem::remove(path);
    }
  }
  return kept;
}

}  // namespace

RunEnd JobRunner::run_database(const server::Claim& claim,
                               const CaseSpec& spec,
                               const std::string& fingerprint) {
  const server::Lease& lease = claim.lease;
  const long long id = lease.run_id;
  Heartbeat heartbeat(connect_(), lease, settings_.heartbeat_s);
  try {
    const std::string dir = settings_.data_dir + "/runs/" + std::to_string(id);
    std::filesystem::create_directories(dir + "/checkpoints");
    const io::CheckpointStore store(dir);
    std::optional<io::DatabaseCheckpoint> resumed =
        newest_verified(*backend_, lease, dir, fingerprint, io::read_database_checkpoint);
    std::optional<flow::DatabaseBuilder> builder;
    if (resumed) {
      builder.emplace(flow::DatabaseBuilder::resume(spec, std::move(resumed->state)));
    } else {
      builder.emplace(spec);
    }
    const int first_item = builder->items_done();
    // The stored points are exactly those the builder continues from.
    if (!backend_->discard_after(lease, resumed ? first_item : -1)) return RunEnd::kLeaseLost;
    std::printf("worker: run %lld %s the database at item %d/%d\n",
                id,
                resumed ? "resumes" : "starts",
                first_item,
                builder->items_total());
    std::fflush(stdout);

    const io::CheckpointMeta meta{claim.case_json, fingerprint, std::to_string(id)};
    const Clock::time_point started = Clock::now();
    while (!builder->finished()) {
      if (stopping()) {
        backend_->release(lease);
        std::printf("worker: run %lld released at item %d\n", id, builder->items_done());
        return RunEnd::kReleased;
      }
      const std::size_t points_before = builder->state().points.size();
      builder->next();
      if (heartbeat.lost()) return RunEnd::kLeaseLost;

      const int done = builder->items_done();
      const std::string path = dir + "/checkpoints/" + server::checkpoint_file_name(done);
      io::write_database_checkpoint(path, meta, builder->state());
      const std::vector<int> kept = keep_two_generations(store);
      const std::string sha256 = io::sha256_file_hex(path);
      const std::optional<std::string> registered =
          backend_->upload_checkpoint(lease, path, done, sha256);
      if (!registered) return RunEnd::kLeaseLost;
      server::ProgressReport report;
      const std::vector<flow::DatabasePoint>& points = builder->state().points;
      for (std::size_t n = points_before; n < points.size(); ++n) {
        report.points.push_back(server::point_row(static_cast<int>(n) + 1, points[n]));
      }
      const auto bytes = static_cast<std::int64_t>(std::filesystem::file_size(path));
      report.checkpoint = server::CheckpointRow{done, 0.0, *registered, sha256, bytes, 0.0};
      report.checkpoint_steps_on_disk = kept;
      report.eta_s = seconds_since(started) / (done - first_item) * (builder->items_total() - done);
      if (!backend_->report(lease, report)) return RunEnd::kLeaseLost;
      if (!report.points.empty()) {
        const server::DatabasePointRow& p = report.points.back();
        std::printf(
            "worker: run %lld item %d/%d %s delta %+g phi %+g deg Cl %+.4e cycles %d (%.1f "
            "orders), ~%.0f s left\n",
            id,
            done,
            builder->items_total(),
            p.sweep.c_str(),
            p.delta_deg,
            p.phi_deg,
            p.Cl,
            p.cycles,
            p.residual_drop_orders,
            *report.eta_s);
      } else {
        std::printf("worker: run %lld item %d/%d: roll damping C_lp %+.4e\n",
                    id,
                    done,
                    builder->items_total(),
                    builder->state().damping->clp);
      }
      std::fflush(stdout);
    }

    const std::string file = dir + "/database.h5";
    io::write_aero_database(file, builder->result(), claim.case_json);
    const std::optional<std::int64_t> database =
        backend_->complete_database(lease, file, io::sha256_file_hex(file));
    if (!database) return RunEnd::kLeaseLost;
    std::printf(
        "worker: run %lld succeeded: database %lld\n", id, static_cast<long long>(*database));
    return RunEnd::kSucceeded;
  } catch (const flow::Diverged& e) {
    // A point whose flow diverges leaves the table with a hole: the case cannot give a database.
    std::fprintf(stderr, "worker: run %lld: %s\n", id, e.what());
    backend_->fail_run(lease, std::string("the flow diverged: ") + e.what());
    return RunEnd::kFailed;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "worker: run %lld: %s\n", id, e.what());
    backend_->fail_attempt(lease, e.what());
    return RunEnd::kRetry;
  }
}

}  // namespace rollsim::worker
