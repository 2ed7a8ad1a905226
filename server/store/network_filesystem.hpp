// SPDX-License-Identifier: MIT
// The study database stays on a local disk: SQLite's POSIX locks and the shared memory of its
// WAL (the -shm file, mapped by every connection) are unreliable on a filesystem that other
// machines share, so a database there can be corrupted or can deadlock. Workers on other
// machines use the REST API (rollsim-worker --server URL) instead.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace rollsim::server {

// The name of the network or shared-disk cluster filesystem whose statfs(2) f_type is `f_type`,
// nullopt for any other. FUSE is not among them: sshfs, glusterfs and a local FUSE filesystem
// share its one magic, so the magic cannot tell.
std::optional<std::string_view> network_filesystem(long f_type);

// Why a database at `path` on a filesystem of `f_type` is refused, naming --db, the filesystem
// and what to do instead; nullopt if it is not on a network filesystem.
std::optional<std::string> network_database_refusal(const std::string& path, long f_type);

// Throws std::invalid_argument with network_database_refusal if `path` (or its directory, before
// the file exists) is on a network filesystem. A path that statfs cannot read passes: opening it
// will say what is wrong.
void require_local_database(const std::string& path);

}  // namespace rollsim::server
