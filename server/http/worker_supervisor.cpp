// SPDX-License-Identifier: MIT
#include "http/worker_supervisor.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace rollsim::server {

WorkerSupervisor::WorkerSupervisor(std::vector<std::string> command, std::string log_dir, int count)
    : command_(std::move(command)), log_dir_(std::move(log_dir)) {
  std::filesystem::create_directories(log_dir_);
  for (int k = 0; k < count; ++k) pids_.push_back(spawn(k));
  watcher_ = std::thread([this] { watch(); });
}

WorkerSupervisor::~WorkerSupervisor() { stop(); }

pid_t WorkerSupervisor::spawn(int k) {
  const std::string log = log_dir_ + "/worker-" + std::to_string(k) + ".log";
  std::vector<std::string> args = command_;
  args.push_back("--name");
  args.push_back("local-" + std::to_string(k));
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("cannot start a worker: fork failed");
  if (pid == 0) {
    // Only async-signal-safe calls until exec.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(1);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      close(fd);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  std::printf(
      "server: worker %d started (pid %d), log %s\n", k, static_cast<int>(pid), log.c_str());
  std::fflush(stdout);
  return pid;
}

void WorkerSupervisor::watch() {
  while (!stopping_) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    for (std::size_t k = 0; k < pids_.size(); ++k) {
      int status = 0;
      if (pids_[k] <= 0 || waitpid(pids_[k], &status, WNOHANG) != pids_[k]) continue;
      std::printf("server: worker %zu (pid %d) ended (%s %d); restarting it\n",
                  k,
                  static_cast<int>(pids_[k]),
                  WIFSIGNALED(status) ? "signal" : "exit code",
                  WIFSIGNALED(status) ? WTERMSIG(status) : WEXITSTATUS(status));
      std::fflush(stdout);
      // A worker that cannot start at all would otherwise be restarted in a tight loop.
      std::this_thread::sleep_for(std::chrono::seconds(1));
      pids_[k] = spawn(static_cast<int>(k));
      ++restarts_;
    }
  }
}

void WorkerSupervisor::stop() {
  if (stopping_.exchange(true)) return;
  if (watcher_.joinable()) watcher_.join();
  for (pid_t pid : pids_) {
    if (pid > 0) kill(pid, SIGTERM);
  }
  for (pid_t pid : pids_) {
    if (pid > 0) waitpid(pid, nullptr, 0);
  }
}

}  // namespace rollsim::server
