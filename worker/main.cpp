// SPDX-License-Identifier: MIT
// rollsim-worker: runs the study service's queued runs on this machine, against the study
// database file (--db) shared with rollsim-server, or through its REST API (--server) from
// another machine.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "job_runner.hpp"
#include "run_backend.hpp"
#include "server_client.hpp"

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void request_stop(int signal) { g_stop_signal = signal; }

std::string host_name() {
  char host[256] = "host";
  gethostname(host, sizeof host - 1);
  return host;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rollsim-worker: claims and runs the queued runs of the study service"};
  std::string db;
  rollsim::worker::RemoteSettings remote;
  if (const char* token = std::getenv("ROLLSIM_TOKEN")) remote.token = token;
  rollsim::worker::WorkerSettings settings;
  settings.name = host_name();
  rollsim::server::QueueSettings queue;
  CLI::Option_group* service = app.add_option_group("service", "where the runs come from");
  service->add_option("--db", db, "the study database (SQLite file) of rollsim-server");
  CLI::Option* server = service->add_option(
      "--server", remote.url, "rollsim-server's URL (http://host:port), from another machine");
  service->require_option(1);
  app.add_option("--token", remote.token, "the server's bearer token (or ROLLSIM_TOKEN)")
      ->needs(server);
  app.add_option("--data", settings.data_dir, "data directory: run directories, checkpoints")
      ->required();
  app.add_option("--name", settings.name, "this worker's name in the attempts (\":pid\" follows)")
      ->capture_default_str();
  app.add_option("--lease", queue.lease_s, "lease [s] of a claim and of each heartbeat")
      ->capture_default_str()
      ->excludes(server);
  CLI::Option* heartbeat =
      app.add_option("--heartbeat",
                     settings.heartbeat_s,
                     "seconds between heartbeats (with --server: a third of the server's lease)")
          ->capture_default_str();
  app.add_option("--poll", settings.poll_s, "seconds between claims while the queue is empty")
      ->capture_default_str();
  app.add_option("--report-every",
                 settings.report_every_s,
                 "seconds between history reports between checkpoints")
      ->capture_default_str();
  app.add_option("--exit-when-idle",
                 settings.exit_when_idle_s,
                 "exit 0 once no run was there to claim for S seconds (alone: at the first)")
      ->expected(0, 1)
      ->default_str("0")
      ->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);

  settings.name += ":" + std::to_string(getpid());
  // Checkpoint paths are registered as they are written: absolute, whoever reads them.
  settings.data_dir = std::filesystem::absolute(settings.data_dir).string();
  std::signal(SIGTERM, request_stop);
  std::signal(SIGINT, request_stop);
  try {
    std::function<std::unique_ptr<rollsim::worker::RunBackend>()> connect = [&] {
      return std::make_unique<rollsim::worker::LocalBackend>(db, queue);
    };
    if (!remote.url.empty()) {
      // The server's lease sets the pace; a wrong URL or token fails here, not at each claim.
      const rollsim::server::QueueSettings service_queue =
          rollsim::worker::RemoteBackend(remote).queue_settings();
      if (heartbeat->count() == 0) settings.heartbeat_s = service_queue.lease_s / 3;
      // Beyond the lease a retried write can only find it expired.
      remote.retry_for_s = service_queue.lease_s;
      remote.heartbeat_retry_for_s = settings.heartbeat_s;
      connect = [&] { return std::make_unique<rollsim::worker::RemoteBackend>(remote); };
    }
    rollsim::worker::JobRunner runner(settings, connect, g_stop_signal);
    std::printf("worker %s: serving %s\n",
                settings.name.c_str(),
                remote.url.empty() ? db.c_str() : remote.url.c_str());
    std::fflush(stdout);
    return runner.serve();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rollsim-worker: %s\n", e.what());
    return 1;
  }
}
