// SPDX-License-Identifier: MIT
// The steady start's solution file: read when the case names one, checked against the checksum
// that steady.restart_from records, and every file that cannot be used an input error naming the
// key and the file.
#include "run/steady_restart.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "io/sha256.hpp"
#include "run/input_error.hpp"
#include "scratch_files.hpp"

namespace rollsim::run {
namespace {

// The message of the InputError that reading `steady` throws; "" if it reads.
std::string input_error(const SteadySettings& steady) {
  try {
    read_steady_restart(steady);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

class SteadyRestart : public ::testing::Test {
 protected:
  SteadyRestart() : path_(scratch_.file("solution.h5")) {
    io::SolutionFile file;
    file.case_json = "{}";
    file.cycles = 12;
    file.nodes = Array3<Vec3>(3, 3, 3, Vec3::Zero());
    file.U = Array3<Cons>(2, 2, 2, Cons(1.0, Vec3(0.5, 0.0, 0.25), 2.5));
    io::write_solution_hdf5(path_, file);
  }

  testing::ScratchDirectory scratch_;
  std::string path_;
};

TEST_F(SteadyRestart, ReadsTheFileTheCaseNames) {
  EXPECT_FALSE(read_steady_restart(SteadySettings{})) << "the free stream";
  SteadySettings steady;
  steady.restart = path_;
  const std::optional<io::SolutionFile> file = read_steady_restart(steady);
  ASSERT_TRUE(file);
  EXPECT_EQ(file->cycles, 12);
  EXPECT_EQ(file->U(1, 1, 1).q(3), 0.25);
  steady.restart_from = StoredRestart{4, io::sha256_file_hex(path_)};
  EXPECT_EQ(input_error(steady), "") << "the file has the recorded SHA-256";
}

TEST_F(SteadyRestart, AFileThatCannotBeUsedIsAnInputErrorNamingIt) {
  SteadySettings steady;
  steady.restart_from = StoredRestart{4, std::string(64, '0')};
  EXPECT_TRUE(input_error(steady).starts_with(
      "steady.restart_from: run 4 names a stored run, which the study service resolves"));
  steady.restart = path_;
  EXPECT_EQ(input_error(steady),
            "steady.restart: " + path_ + ": its SHA-256 is not " + std::string(64, '0') +
                ", that of run 4's steady solution (steady.restart_from.sha256): the file has "
                "changed");
  steady.restart_from.reset();
  steady.restart = scratch_.file("missing.h5");
  EXPECT_TRUE(input_error(steady).starts_with("steady.restart: " + steady.restart + ": "));
  std::ofstream(scratch_.file("text.h5")) << "not a solution";
  steady.restart = scratch_.file("text.h5");
  EXPECT_TRUE(input_error(steady).starts_with("steady.restart: " + steady.restart + ": "));
}

}  // namespace
}  // namespace rollsim::run
