// SPDX-License-Identifier: MIT
// rollsim-server: wiring only. Migrates the database, serves the API and the page, supervises
// the local workers, returns expired leases to the queue, and stops cleanly on SIGTERM/SIGINT.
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
#include "http/worker_supervisor.hpp"
#include "store/db.hpp"
#include "store/job_queue.hpp"

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void request_stop(int signal) { g_stop_signal = signal; }

std::string beside_this_binary(const std::string& name) {
  return (std::filesystem::read_symlink("/proc/self/exe").parent_path() / name).string();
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
  app.add_option("--db", o.db, "the study database (SQLite file, created if absent)")->required();
  app.add_option("--data", o.data, "data directory: run directories, worker logs")->required();
  app.add_option("--port", o.port, "TCP port (0: any free port)")->capture_default_str();
  app.add_option("--bind", o.bind, "address to listen on")->capture_default_str();
  app.add_option("--workers", o.workers, "local worker processes to supervise")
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
  CLI11_PARSE(app, argc, argv);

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
    http.stop();
    listener.join();
    std::printf("server: stopped\n");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rollsim-server: %s\n", e.what());
    return 1;
  }
}
