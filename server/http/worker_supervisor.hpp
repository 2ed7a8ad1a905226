// SPDX-License-Identifier: MIT
// The local workers of `rollsim-server --workers N`: N rollsim-worker processes on the server's
// database, each logging to DATA/logs/worker-<k>.log, restarted when one dies, and sent SIGTERM
// (finish the step, checkpoint, release) when the server stops. A worker also gets SIGTERM if
// the server itself is killed (PR_SET_PDEATHSIG), so its run is released, not left to expire.
#pragma once

#include <sys/types.h>

#include <atomic>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace rollsim::server {

class WorkerSupervisor {
 public:
  // `command`: the worker's argv (binary first); `log_dir` receives the logs.
  WorkerSupervisor(std::vector<std::string> command, std::string log_dir, int count);
  ~WorkerSupervisor();  // stop()
  WorkerSupervisor(const WorkerSupervisor&) = delete;
  WorkerSupervisor& operator=(const WorkerSupervisor&) = delete;

  // SIGTERM to every worker, then waits for them all.
  void stop();
  int restarts() const { return restarts_.load(); }

 private:
  pid_t spawn(int k);
  void watch();

  std::vector<std::string> command_;
  std::string log_dir_;
  std::vector<pid_t> pids_;
  std::mutex mutex_;
  std::atomic<bool> stopping_{false};
  std::atomic<int> restarts_{0};
  std::thread watcher_;
};

}  // namespace rollsim::server
