// SPDX-License-Identifier: MIT
#include "io/aero_database_hdf5.hpp"
#include "run_backend.hpp"

namespace rollsim::worker {

LocalBackend::LocalBackend(const std::string& db_path, server::QueueSettings settings)
    : db_(db_path), queue_(db_, settings), results_(db_) {}

std::optional<server::Claim> LocalBackend::claim(const std::string& worker) {
  return queue_.claim(worker);
}
bool LocalBackend::heartbeat(const server::Lease& lease) { return queue_.heartbeat(lease); }
bool LocalBackend::release(const server::Lease& lease) { return queue_.release(lease); }
bool LocalBackend::fail_attempt(const server::Lease& lease, const std::string& error) {
  return queue_.fail_attempt(lease, error);
}
bool LocalBackend::fail_run(const server::Lease& lease, const std::string& error) {
  return queue_.fail_run(lease, error);
}
std::vector<server::CheckpointRow> LocalBackend::checkpoints(const server::Lease& lease) {
  return results_.checkpoints(lease.run_id);
}
bool LocalBackend::discard_after(const server::Lease& lease, int step) {
  return results_.discard_after(lease, step);
}
bool LocalBackend::report(const server::Lease& lease, const server::ProgressReport& report) {
  return results_.report(lease, report, queue_.settings().lease_s);
}
bool LocalBackend::complete(const server::Lease& lease,
                            const std::vector<server::OutcomeRow>& outcomes) {
  return results_.complete(lease, outcomes);
}
std::optional<std::string> LocalBackend::upload_checkpoint(const server::Lease&,
                                                           const std::string& local_path,
                                                           int,
                                                           const std::string&) {
  return local_path;
}
std::string LocalBackend::fetch_checkpoint(const server::Lease&,
                                           const server::CheckpointRow& row,
                                           const std::string&) {
  return row.path;
}

bool LocalBackend::store_steady_solution(const server::Lease& lease,
                                         const std::string& local_path,
                                         const std::string& sha256) {
  return results_.store_steady_solution(lease, local_path, sha256);
}
std::string LocalBackend::fetch_steady_solution(const server::Lease&,
                                                const SteadySettings& steady,
                                                const std::string&) {
  return steady.restart;
}

std::optional<std::int64_t> LocalBackend::complete_database(const server::Lease& lease,
                                                            const std::string& local_path,
                                                            const std::string& sha256) {
  return results_.complete_database(
      lease, io::read_aero_database(local_path).database, local_path, sha256);
}

}  // namespace rollsim::worker
