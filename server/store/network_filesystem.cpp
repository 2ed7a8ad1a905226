// SPDX-License-Identifier: MIT
#include "store/network_filesystem.hpp"

#include <sys/vfs.h>

#include <array>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <utility>

namespace rollsim::server {
namespace {

// statfs(2) magics: linux/magic.h has most; Lustre, GPFS, BeeGFS and PanFS are built outside
// the kernel tree, and OrangeFS and GFS2 keep theirs in their own headers.
constexpr std::array<std::pair<std::uint32_t, std::string_view>, 17> kNetworkFilesystems = {{
    {0x6969, "NFS"},           // NFS_SUPER_MAGIC, every NFS version
    {0x517B, "SMB"},           // SMB_SUPER_MAGIC, the old smbfs
    {0xFF534D42, "CIFS"},      // CIFS_SUPER_MAGIC
    {0xFE534D42, "SMB2"},      // SMB2_SUPER_MAGIC, cifs.ko speaking SMB2 and 3
    {0x0BD00BD0, "Lustre"},    // LL_SUPER_MAGIC
    {0x47504653, "GPFS"},      // "GPFS", IBM Storage Scale
    {0x19830326, "BeeGFS"},    // FhGFS's magic, kept by BeeGFS
    {0x00C36400, "CephFS"},    // CEPH_SUPER_MAGIC
    {0x01021997, "9p"},        // V9FS_MAGIC
    {0x5346414F, "AFS"},       // AFS_SUPER_MAGIC, OpenAFS
    {0x6B414653, "AFS"},       // AFS_FS_MAGIC, the kernel's kAFS
    {0x73757245, "Coda"},      // CODA_SUPER_MAGIC
    {0x564C, "NCP"},           // NCP_SUPER_MAGIC, NetWare
    {0xAAD7AAEA, "PanFS"},     // Panasas
    {0x20030528, "OrangeFS"},  // ORANGEFS_SUPER_MAGIC (PVFS2)
    {0x01161970, "GFS2"},      // GFS2_MAGIC, a disk shared by the cluster's nodes
    {0x7461636F, "OCFS2"},     // OCFS2_SUPER_MAGIC, likewise
}};

}  // namespace

std::optional<std::string_view> network_filesystem(long f_type) {
  // The magics are 32 bits; a kernel or libc may hand the larger ones sign-extended.
  const auto magic = static_cast<std::uint32_t>(f_type);
  for (const auto& [known, name] : kNetworkFilesystems) {
    if (known == magic) return name;
  }
  return std::nullopt;
}

std::optional<std::string> network_database_refusal(const std::string& path, long f_type) {
  const std::optional<std::string_view> name = network_filesystem(f_type);
  if (!name) return std::nullopt;
  char magic[16];
  std::snprintf(
      magic, sizeof magic, "0x%X", static_cast<unsigned>(static_cast<std::uint32_t>(f_type)));
  return "--db: " + path + " is on " + std::string(*name) + " (statfs magic " + magic +
         "), a network filesystem: SQLite's locks and the shared memory of its WAL are "
         "unreliable across machines, so the database must be on a local disk of the server's "
         "machine; workers on other machines use --server URL";
}

void require_local_database(const std::string& path) {
  struct statfs fs {};
  if (statfs(path.c_str(), &fs) != 0) {
    if (errno != ENOENT) return;
    // The file does not exist yet: its directory is where SQLite will create it.
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    if (statfs(dir.empty() ? "." : dir.c_str(), &fs) != 0) return;
  }
  if (auto refusal = network_database_refusal(path, fs.f_type)) {
    throw std::invalid_argument(*refusal);
  }
}

}  // namespace rollsim::server
