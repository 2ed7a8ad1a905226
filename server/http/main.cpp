// SPDX-License-Identifier: MIT
// rollsim-server: wiring only. Migrates the database, serves the API and the page, supervises
// the local workers, returns expired leases to the queue, and stops cleanly on SIGTERM/SIGINT.
// `rollsim-server backup` copies the database consistently, the server running or not.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <thread>

#include "http/http_service.hpp"
#include "http/server_options.hpp"
#include "http/slurm_executor.hpp"
#include "http/worker_supervisor.hpp"
#include "store/backup.hpp"
#include "store/db.hpp"
#include "store/job_queue.hpp"

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void request_stop(int signal) { g_stop_signal = signal; }

std::string beside_this_binary(const std::string& name) {
  return (std::filesystem::read_symlink("/proc/self/exe").parent_path() / name).string();
}

// The backup command: errors name the option at fault.
int backup(const std::string& db, const std::string& to) {
  try {
    // Opening a missing file would make an empty database, and back that up.
    if (!std::filesystem::is_regular_file(db)) {
      throw std::invalid_argument("--db: " + db + ": no such file");
    }
    const std::filesystem::path dir = std::filesystem::path(to).parent_path();
    if (!std::filesystem::is_directory(dir.empty() ? "." : dir)) {
      throw std::invalid_argument("--to: no directory " + dir.string());
    }
    rollsim::server::Db source(db);
    const std::int64_t bytes = rollsim::server::backup_database(source, to);
    std::printf(
        "backup: %s -> %s (%lld bytes)\n", db.c_str(), to.c_str(), static_cast<long long>(bytes));
    return 0;
  } catch (const rollsim::server::BackupTargetExists& e) {
    std::fprintf(stderr, "rollsim-server backup: --to: %s\n", e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rollsim-server backup: %s\n", e.what());
  }
  return 1;
}

// The server's URL as the nodes reach it: this machine's name when it listens on every address.
std::string server_url_for_nodes(const rollsim::server::ServerOptions& o, int port) {
  if (!o.slurm.server_url.empty()) return o.slurm.server_url;
  std::string host = o.bind;
  if (host == "0.0.0.0" || host == "::") {
    char name[256] = {};
    gethostname(name, sizeof name - 1);
    host = name;
  } else if (host.find(':') != std::string::npos) {
    host = "[" + host + "]";
  }
  return "http://" + host + ":" + std::to_string(port);
}

}  // namespace

int main(int argc, char** argv) {
  using rollsim::server::ServerOptions;
  CLI::App app{"rollsim-server: the study service's REST API, page, queue and workers"};
  ServerOptions o;
  o.web_dir = ROLLSIM_SOURCE_DIR "/web";
  o.studies_dir = ROLLSIM_SOURCE_DIR "/studies";
  o.worker_binary = beside_this_binary("rollsim-worker");
  if (const char* token = std::getenv("ROLLSIM_TOKEN")) o.token = token;
  // Required unless the command is backup (CLI11 would require them of a subcommand too).
  CLI::Option* db_option =
      app.add_option("--db", o.db, "the study database (SQLite file, created if absent)");
  CLI::Option* data_option =
      app.add_option("--data", o.data, "data directory: run directories, worker logs");
  app.add_option("--port", o.port, "TCP port (0: any free port)")->capture_default_str();
  app.add_option("--bind", o.bind, "address to listen on")->capture_default_str();
  app.add_option("--executor", o.executor, "where workers run: local (--workers N) or slurm")
      ->capture_default_str();
  app.add_option("--workers", o.workers, "local worker processes to supervise")
      ->capture_default_str();
  o.slurm.script = ROLLSIM_SOURCE_DIR "/scripts/slurm/workers.sbatch";
  app.add_option("--slurm-partition", o.slurm.partition, "sbatch --partition of the jobs");
  app.add_option("--slurm-account", o.slurm.account, "sbatch --account of the jobs");
  app.add_option("--slurm-time", o.slurm.time, "sbatch --time of a job, e.g. 12:00:00");
  app.add_option("--slurm-cpus-per-task", o.slurm.cpus_per_task, "CPUs (OpenMP threads) a job");
  app.add_option("--slurm-mem", o.slurm.mem, "sbatch --mem of a job, e.g. 4G");
  app.add_option("--slurm-worker", o.slurm.worker, "the rollsim-worker binary on the nodes")
      ->capture_default_str();
  app.add_option("--slurm-sbatch-arg", o.slurm.sbatch_args, "another sbatch option (repeatable)");
  app.add_option("--slurm-max-jobs", o.slurm.max_jobs, "jobs pending or running at most")
      ->capture_default_str();
  app.add_option("--slurm-idle", o.slurm.idle_s, "a job's worker exits after this long idle [s]")
      ->capture_default_str();
  app.add_option("--slurm-script", o.slurm.script, "the batch script of a job")
      ->capture_default_str();
  app.add_option("--slurm-server-url", o.slurm.server_url, "the server's URL from the nodes");
  app.add_option("--slurm-poll", o.slurm.poll_s, "between reconciliations with squeue [s]")
      ->capture_default_str();
  app.add_option("--slurm-cancel-grace",
                 o.slurm.cancel_grace_s,
                 "from SIGTERM to a cancelled run's job to scancel [s]")
      ->capture_default_str();
  app.add_option("--token", o.token, "bearer token for writes (or ROLLSIM_TOKEN)");
  app.add_option("--web", o.web_dir, "directory of the page served at /")->capture_default_str();
  app.add_option("--studies", o.studies_dir, "directory of the bundled studies")
      ->capture_default_str();
  app.add_option("--worker-binary", o.worker_binary, "the rollsim-worker to start")
      ->capture_default_str();
  app.add_option("--worker-arg", o.worker_args, "an argument passed on to each worker");
  app.add_option("--lease", o.lease_s, "lease of a claim [s]")->capture_default_str();
  app.add_option("--max-attempts", o.max_attempts, "infrastructure failures before dead")
      ->capture_default_str();
  app.add_option("--max-event-streams", o.max_event_streams, "concurrent SSE clients")
      ->capture_default_str();
  app.add_option("--max-connections", o.max_connections, "connections served at once (503 beyond)")
      ->capture_default_str();
  app.add_option("--max-connections-per-client",
                 o.max_connections_per_client,
                 "connections from one address at once (429 beyond)")
      ->capture_default_str();
  app.add_option("--header-timeout", o.header_timeout_s, "for a request's line and headers [s]")
      ->capture_default_str();
  app.add_option("--read-timeout", o.read_timeout_s, "the longest pause in a request body [s]")
      ->capture_default_str();
  CLI::App* backup_command = app.add_subcommand(
      "backup", "copy the study database consistently (SQLite's online backup) to a new file");
  std::string backup_db;
  std::string backup_to;
  backup_command->add_option("--db", backup_db, "the study database")->required();
  backup_command->add_option("--to", backup_to, "the copy: a new file")->required();
  try {
    app.parse(argc, argv);
    if (!*backup_command) {
      for (const CLI::Option* option : {db_option, data_option}) {
        if (option->count() == 0) throw CLI::RequiredError(option->get_name());
      }
    }
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (*backup_command) return backup(backup_db, backup_to);

  try {
    o.validate();
    std::filesystem::create_directories(o.data);
    {
      rollsim::server::Db db(o.db);
      std::printf("server: %s at schema version %d\n", o.db.c_str(), rollsim::server::migrate(db));
    }
    rollsim::server::HttpService http(o);
    const int port = http.bind();
    std::printf("server: listening on http://%s:%d/\n", o.bind.c_str(), port);
    std::fflush(stdout);
    std::thread listener([&] { http.listen(); });

    std::signal(SIGTERM, request_stop);
    std::signal(SIGINT, request_stop);
    std::optional<rollsim::server::WorkerSupervisor> workers;
    if (o.workers > 0) {
      std::vector<std::string> command = {
          o.worker_binary, "--db", o.db, "--data", o.data, "--lease", std::to_string(o.lease_s)};
      command.insert(command.end(), o.worker_args.begin(), o.worker_args.end());
      workers.emplace(command, o.data + "/logs", o.workers);
    }
    std::optional<rollsim::server::SlurmExecutor> slurm;
    if (o.executor == "slurm") {
      const std::string url = server_url_for_nodes(o, port);
      std::printf("server: Slurm executor, workers reach the server at %s\n", url.c_str());
      std::fflush(stdout);
      slurm.emplace(o, url);
    }
    // Runs whose worker vanished go back to the queue even when no worker is claiming.
    rollsim::server::Db db(o.db);
    rollsim::server::JobQueue queue(db, {o.lease_s, o.max_attempts});
    const auto reap_every = std::chrono::duration<double>(std::min(5.0, o.lease_s / 4));
    auto next_reap = std::chrono::steady_clock::now();
    while (g_stop_signal == 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (std::chrono::steady_clock::now() < next_reap) continue;
      next_reap = std::chrono::steady_clock::now() +
                  std::chrono::duration_cast<std::chrono::steady_clock::duration>(reap_every);
      try {
        rollsim::server::Transaction t(db);
        queue.expire_leases(rollsim::server::now_s());
        t.commit();
      } catch (const std::exception& e) {
        std::fprintf(stderr, "server: lease check failed: %s\n", e.what());
      }
    }
    std::printf("server: stopping (signal %d)\n", static_cast<int>(g_stop_signal));
    std::fflush(stdout);
    if (workers) workers->stop();
    if (slurm) slurm->stop();
    http.stop();
    listener.join();
    std::printf("server: stopped\n");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rollsim-server: %s\n", e.what());
    return 1;
  }
}
