// SPDX-License-Identifier: MIT
#include "http/slurm_executor.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>

#include "store/slurm_jobs.hpp"

extern char** environ;

namespace rollsim::server {
namespace {

// A slow controller makes sbatch and squeue retry for a long time; a round must not hang.
constexpr double kCommandTimeoutS = 60.0;

std::string seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", s);
  return text;
}

struct CommandResult {
  int status = -1;  // the exit code; -1 if it could not run or was killed
  std::string out;
  std::string err;
};

// Runs argv[0] from PATH with this process's environment changed by `set` ("NAME=VALUE") and
// without the variables in `unset`: no shell, so no argument is ever re-parsed.
CommandResult run_command(const std::vector<std::string>& argv,
                          const std::vector<std::string>& set = {},
                          const std::vector<std::string>& unset = {}) {
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) {
    const std::string entry = *e;
    const std::string name = entry.substr(0, entry.find('='));
    const auto named = [&name](const std::string& s) { return s.substr(0, s.find('=')) == name; };
    if (std::none_of(set.begin(), set.end(), named) &&
        std::find(unset.begin(), unset.end(), name) == unset.end()) {
      env.push_back(entry);
    }
  }
  env.insert(env.end(), set.begin(), set.end());
  std::vector<char*> args;
  std::vector<char*> envp;
  std::vector<std::string> argv_copy = argv;
  for (std::string& a : argv_copy) args.push_back(a.data());
  args.push_back(nullptr);
  for (std::string& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);

  int out_pipe[2];
  int err_pipe[2];
  CommandResult result;
  if (pipe2(out_pipe, O_CLOEXEC) != 0) return result;
  if (pipe2(err_pipe, O_CLOEXEC) != 0) {
    close(out_pipe[0]);
    close(out_pipe[1]);
    return result;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], STDERR_FILENO);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  close(out_pipe[1]);
  close(err_pipe[1]);
  if (spawned != 0) {
    result.err = argv[0] + ": " + std::strerror(spawned);
    close(out_pipe[0]);
    close(err_pipe[0]);
    return result;
  }
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(kCommandTimeoutS);
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* sinks[2] = {&result.out, &result.err};
  int open_pipes = 2;
  bool timed_out = false;
  while (open_pipes > 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    if (poll(fds, 2, static_cast<int>(left.count())) < 0 && errno != EINTR) break;
    for (int k = 0; k < 2; ++k) {
      if (fds[k].fd < 0 || fds[k].revents == 0) continue;
      char buffer[4096];
      const ssize_t n = read(fds[k].fd, buffer, sizeof buffer);
      if (n > 0) {
        sinks[k]->append(buffer, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        close(fds[k].fd);
        fds[k].fd = -1;
        --open_pipes;
      }
    }
  }
  for (pollfd& f : fds) {
    if (f.fd >= 0) close(f.fd);
  }
  if (timed_out) kill(pid, SIGKILL);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out) {
    result.err += argv[0] + ": no answer within " + seconds(kCommandTimeoutS) + " s";
  } else if (WIFEXITED(status)) {
    result.status = WEXITSTATUS(status);
  }
  return result;
}

// The first line of a command's complaint, for the log.
std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

void log_job(const char* format, std::int64_t job_id, const std::string& detail = "") {
  std::printf(format, static_cast<long long>(job_id), detail.c_str());
  std::fflush(stdout);
}

}  // namespace

SlurmExecutor::SlurmExecutor(const ServerOptions& options, std::string server_url)
    : options_(options),
      server_url_(std::move(server_url)),
      comment_("rollsim:" + std::filesystem::weakly_canonical(options.db).string()),
      thread_([this] { loop(); }) {}

SlurmExecutor::~SlurmExecutor() { stop(); }

void SlurmExecutor::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void SlurmExecutor::loop() {
  Db db(options_.db);
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    lock.unlock();
    try {
      round(db);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "server: Slurm round failed: %s\n", e.what());
    }
    lock.lock();
    wake_.wait_for(
        lock, std::chrono::duration<double>(options_.slurm.poll_s), [this] { return stopping_; });
  }
}

void SlurmExecutor::round(Db& db) {
  update_states(db);
  signal_cancelled(db);
  const int submitted = submit(db);
  if (first_round_) {
    // What a restarted server found: the jobs it carries on with rather than submitting anew.
    std::printf("server: Slurm jobs at start-up: %zu live, %d submitted\n",
                SlurmJobStore(db).live_jobs().size() - static_cast<std::size_t>(submitted),
                submitted);
    std::fflush(stdout);
    first_round_ = false;
  }
}

void SlurmExecutor::update_states(Db& db) {
  const CommandResult squeue = run_command(
      {"squeue", "--noheader", "--me", "--states=all", std::string("--format=") + kSqueueFormat});
  // Nothing is concluded from a squeue that failed: the jobs may well be running.
  if (squeue.status != 0) {
    std::fprintf(stderr, "server: squeue failed: %s\n", first_line(squeue.err).c_str());
    return;
  }
  const std::vector<SlurmQueueEntry> listed = parse_squeue(squeue.out);
  SlurmJobStore jobs(db);
  std::vector<std::pair<std::int64_t, std::string>> states;
  for (const SlurmJob& job : jobs.live_jobs()) {
    const auto entry = std::find_if(
        listed.begin(), listed.end(), [&job](const auto& e) { return e.job_id == job.job_id; });
    std::string state;
    if (entry != listed.end()) {
      state = entry->state;
    } else {
      // squeue forgets a job MinJobAge after it ended; scontrol may still show how.
      const CommandResult show =
          run_command({"scontrol", "show", "job", "--oneliner", std::to_string(job.job_id)});
      state = show.status == 0 ? parse_scontrol_state(show.out).value_or("GONE") : "GONE";
    }
    if (state != job.state) states.emplace_back(job.job_id, state);
  }
  Transaction t(db);
  const double now = now_s();
  for (const SlurmQueueEntry& e : listed) {
    if (e.comment != comment_ || !slurm_state_is_live(e.state)) continue;
    const bool known = [&] {
      Statement s(db, "SELECT 1 FROM slurm_jobs WHERE job_id = ?");
      s.bind(1, e.job_id);
      return s.step();
    }();
    if (!known) {
      jobs.add(e.job_id, e.state, now);
      log_job("server: Slurm job %lld found in squeue (%s), not in the table: adopted\n",
              e.job_id,
              e.state);
    }
  }
  for (const auto& [job_id, state] : states) {
    jobs.set_state(job_id, state, now);
    log_job("server: Slurm job %lld is %s\n", job_id, state);
  }
  t.commit();
}

void SlurmExecutor::signal_cancelled(Db& db) {
  SlurmJobStore jobs(db);
  const SlurmQueueView view = jobs.view();
  // SIGTERM to the batch shell, which passes it on (--signal=B:TERM asks the same of Slurm at
  // the time limit): the worker ends its step and exits, and the job ends by itself.
  for (const std::int64_t job_id : view.cancelled_jobs) {
    const CommandResult r =
        run_command({"scancel", "--signal=TERM", "--batch", std::to_string(job_id)});
    log_job("server: Slurm job %lld held a cancelled run: SIGTERM to its batch shell%s\n",
            job_id,
            r.status == 0 ? "" : " failed: " + first_line(r.err));
    Transaction t(db);
    jobs.mark_term_sent(job_id, now_s());
    t.commit();
  }
  for (const SlurmJob& job : view.live_jobs) {
    if (!job.term_sent_at || job.killed_at ||
        now_s() < *job.term_sent_at + options_.slurm.cancel_grace_s) {
      continue;
    }
    const CommandResult r = run_command({"scancel", std::to_string(job.job_id)});
    log_job("server: Slurm job %lld still live after the grace period: scancel%s\n",
            job.job_id,
            r.status == 0 ? "" : " failed: " + first_line(r.err));
    Transaction t(db);
    jobs.mark_killed(job.job_id, now_s());
    t.commit();
  }
}

int SlurmExecutor::submit(Db& db) {
  SlurmJobStore jobs(db);
  const SlurmQueueView view = jobs.view();
  const std::set<std::int64_t> busy(view.busy_jobs.begin(), view.busy_jobs.end());
  int idle = 0;
  for (const SlurmJob& job : view.live_jobs) {
    idle += slurm_state_may_claim(job.state) && !job.term_sent_at && !busy.count(job.job_id);
  }
  const SlurmOptions& s = options_.slurm;
  const int count = slurm_jobs_to_submit(
      view.queued_runs, idle, static_cast<int>(view.live_jobs.size()), s.max_jobs);
  for (int k = 0; k < count; ++k) {
    std::vector<std::string> argv = {"sbatch",
                                     "--parsable",
                                     "--job-name=rollsim-worker",
                                     "--comment=" + comment_,
                                     "--output=rollsim-worker-%j.out",
                                     "--signal=B:TERM@120",
                                     "--requeue"};
    const auto add = [&argv](const char* option, const std::string& value) {
      if (!value.empty()) argv.push_back(std::string(option) + "=" + value);
    };
    add("--partition", s.partition);
    add("--account", s.account);
    add("--time", s.time);
    add("--cpus-per-task", s.cpus_per_task > 0 ? std::to_string(s.cpus_per_task) : "");
    add("--mem", s.mem);
    argv.insert(argv.end(), s.sbatch_args.begin(), s.sbatch_args.end());
    argv.push_back(s.script);
    // The token travels in the environment, which sbatch hands to the job, never on a
    // command line that ps shows to everyone on the node.
    const CommandResult r = run_command(argv,
                                        {"ROLLSIM_SERVER=" + server_url_,
                                         "ROLLSIM_TOKEN=" + options_.token,
                                         "ROLLSIM_WORKER=" + s.worker,
                                         "ROLLSIM_IDLE=" + seconds(s.idle_s)},
                                        {"ROLLSIM_DATA"});
    const std::optional<std::int64_t> job_id =
        r.status == 0 ? parse_sbatch_job_id(r.out) : std::nullopt;
    if (!job_id) {
      std::fprintf(stderr,
                   "server: sbatch failed (%d): %s\n",
                   r.status,
                   first_line(r.err.empty() ? r.out : r.err).c_str());
      return k;
    }
    Transaction t(db);
    jobs.add(*job_id, "PENDING", now_s());
    t.commit();
    log_job("server: Slurm job %lld submitted for the queued runs%s\n", *job_id);
  }
  return count;
}

}  // namespace rollsim::server
