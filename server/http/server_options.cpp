// SPDX-License-Identifier: MIT
#include "http/server_options.hpp"

#include <arpa/inet.h>

#include <cctype>
#include <stdexcept>

namespace rollsim::server {
namespace {

// All of 127.0.0.0/8 is the loopback network (RFC 1122), not only 127.0.0.1.
bool is_loopback(const std::string& address) {
  in_addr v4{};
  if (inet_pton(AF_INET, address.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  return address == "::1" || address == "localhost";
}

}  // namespace

void ServerOptions::validate() const {
  if (db.empty()) throw std::invalid_argument("--db: must be given");
  if (data.empty()) throw std::invalid_argument("--data: must be given");
  if (port < 0 || port > 65535) throw std::invalid_argument("--port: must be in [0, 65535]");
  if (workers < 0) throw std::invalid_argument("--workers: must be >= 0");
  if (executor != "local" && executor != "slurm") {
    throw std::invalid_argument("--executor: must be local or slurm");
  }
  if (executor == "slurm") {
    if (workers != 0) throw std::invalid_argument("--workers: only with --executor local");
    if (slurm.cpus_per_task < 0) throw std::invalid_argument("--slurm-cpus-per-task: must be >= 0");
    if (slurm.max_jobs < 1) throw std::invalid_argument("--slurm-max-jobs: must be >= 1");
    if (!(slurm.idle_s > 0.0)) throw std::invalid_argument("--slurm-idle: must be positive");
    if (!(slurm.poll_s > 0.0)) throw std::invalid_argument("--slurm-poll: must be positive");
    if (!(slurm.cancel_grace_s >= 0.0)) {
      throw std::invalid_argument("--slurm-cancel-grace: must be >= 0");
    }
    // The workers reach the server from other machines, and every write of theirs needs it.
    if (token.empty()) {
      throw std::invalid_argument("--executor slurm: give --token (or ROLLSIM_TOKEN)");
    }
  }
  // A header's value loses its outer white space on the way: such a token, a blank one above
  // all, would never match, yet would count as a token for a public bind.
  const auto space = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
  if (!token.empty() && (space(token.front()) || space(token.back()))) {
    throw std::invalid_argument("--token: begins or ends with white space (or is blank)");
  }
  if (!is_loopback(bind) && token.empty()) {
    throw std::invalid_argument("--bind: " + bind +
                                " is not a loopback address; give --token (or ROLLSIM_TOKEN)");
  }
  if (!(lease_s > 0.0)) throw std::invalid_argument("--lease: must be positive");
  if (max_attempts < 1) throw std::invalid_argument("--max-attempts: must be >= 1");
  if (max_event_streams < 1) throw std::invalid_argument("--max-event-streams: must be >= 1");
  // A thread each; the event streams hold theirs, and the API must keep some beyond them.
  if (max_connections <= max_event_streams || max_connections > 4096) {
    throw std::invalid_argument("--max-connections: must be in (--max-event-streams, 4096]");
  }
  if (max_connections_per_client < 1 || max_connections_per_client > max_connections) {
    throw std::invalid_argument("--max-connections-per-client: must be in [1, --max-connections]");
  }
  // A day at most: beyond, a time-out is no bound (and std::chrono's would overflow).
  const auto timeout = [](double s) { return s > 0.0 && s <= 86400.0; };
  if (!timeout(header_timeout_s)) {
    throw std::invalid_argument("--header-timeout: must be in (0, 86400] s");
  }
  if (!timeout(read_timeout_s)) {
    throw std::invalid_argument("--read-timeout: must be in (0, 86400] s");
  }
  if (checkpoint_limit < body_limit) {
    throw std::invalid_argument("checkpoint_limit: must be at least body_limit");
  }
}

}  // namespace rollsim::server
