// SPDX-License-Identifier: MIT
// The study database is refused on a network filesystem, told by its statfs magic, and accepted
// on a local one.
#include "store/network_filesystem.hpp"

#include <gtest/gtest.h>
#include <sys/vfs.h>

#include "../solver/scratch_files.hpp"
#include "store/db.hpp"

namespace rollsim::server {
namespace {

TEST(NetworkFilesystem, TheNetworkAndClusterFilesystemsAreToldByTheirMagic) {
  EXPECT_EQ(network_filesystem(0x6969), "NFS");
  EXPECT_EQ(network_filesystem(0x517B), "SMB");
  EXPECT_EQ(network_filesystem(0xFF534D42), "CIFS");
  EXPECT_EQ(network_filesystem(0xFE534D42), "SMB2");
  EXPECT_EQ(network_filesystem(0x0BD00BD0), "Lustre");
  EXPECT_EQ(network_filesystem(0x47504653), "GPFS");
  EXPECT_EQ(network_filesystem(0x19830326), "BeeGFS");
  EXPECT_EQ(network_filesystem(0x00C36400), "CephFS");
  EXPECT_EQ(network_filesystem(0x01021997), "9p");
  EXPECT_EQ(network_filesystem(0x5346414F), "AFS");
  EXPECT_EQ(network_filesystem(0x6B414653), "AFS");
  EXPECT_EQ(network_filesystem(0x73757245), "Coda");
  EXPECT_EQ(network_filesystem(0x564C), "NCP");
  EXPECT_EQ(network_filesystem(0xAAD7AAEA), "PanFS");
  EXPECT_EQ(network_filesystem(0x20030528), "OrangeFS");
  EXPECT_EQ(network_filesystem(0x01161970), "GFS2");
  EXPECT_EQ(network_filesystem(0x7461636F), "OCFS2");
  // A magic above 2^31 handed over sign-extended is the same filesystem.
  EXPECT_EQ(network_filesystem(static_cast<long>(static_cast<std::int32_t>(0xFF534D42))), "CIFS");
}

TEST(NetworkFilesystem, LocalFilesystemsAndFuseAreNot) {
  for (const long local : {0xEF53L,         // ext2/3/4
                           0x58465342L,     // XFS
                           0x9123683EL,     // Btrfs
                           0x01021994L,     // tmpfs
                           0x794C7630L,     // overlayfs, a container's root
                           0x2FC12FC1L,     // ZFS
                           0x65735546L}) {  // FUSE: sshfs and a local one alike
    EXPECT_EQ(network_filesystem(local), std::nullopt) << std::hex << local;
    EXPECT_EQ(network_database_refusal("study.sqlite", local), std::nullopt) << std::hex << local;
  }
}

TEST(NetworkFilesystem, TheRefusalNamesTheOptionTheFilesystemAndWhy) {
  const std::optional<std::string> refusal =
      network_database_refusal("/shared/study.sqlite", 0x6969);
  ASSERT_TRUE(refusal);
  for (const char* part : {"--db: /shared/study.sqlite",
                           "NFS",
                           "0x6969",
                           "network filesystem",
                           "locks",
                           "WAL",
                           "across machines",
                           "--server URL"}) {
    EXPECT_NE(refusal->find(part), std::string::npos) << part << " not in: " << *refusal;
  }
}

TEST(NetworkFilesystem, ADatabaseOnALocalDiskIsAccepted) {
  testing::ScratchDirectory scratch;
  struct statfs fs {};
  ASSERT_EQ(statfs(scratch.path().c_str(), &fs), 0);
  // The scratch directory must be local for this check to mean anything: fail, never skip.
  ASSERT_FALSE(network_filesystem(fs.f_type)) << "the scratch directory is on a network filesystem";
  const std::string path = scratch.file("study.sqlite");
  // Before the file exists (its directory is asked) and after.
  EXPECT_NO_THROW(require_local_database(path));
  { Db db(path); }
  EXPECT_NO_THROW(require_local_database(path));
  EXPECT_NO_THROW(Db db(path));
  // A path that statfs cannot read is left to SQLite to refuse.
  EXPECT_NO_THROW(require_local_database(scratch.file("no/such/dir/study.sqlite")));
}

}  // namespace
}  // namespace rollsim::server
