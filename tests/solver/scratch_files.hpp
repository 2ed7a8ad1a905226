// SPDX-License-Identifier: MIT
// What the file-format tests share: a scratch directory, damage done to a file on purpose, where
// a dataset's bytes lie in an HDF5 file, the check that an error names the file, and the fields
// of a CSV row.
#pragma once

#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace rollsim::testing {

// A fresh directory under the system's temporary directory, removed with everything in it.
class ScratchDirectory {
 public:
  ScratchDirectory() {
    std::random_device seed;
    const std::string name =
        "rollsim_test_" + std::to_string(::getpid()) + "_" + std::to_string(seed());
    path_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::create_directories(path_);
  }
  ScratchDirectory(const ScratchDirectory&) = delete;
  ScratchDirectory& operator=(const ScratchDirectory&) = delete;
  ~ScratchDirectory() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline void overwrite_bytes(const std::string& path,
                            std::uintmax_t offset,
                            std::size_t count,
                            unsigned char value) {
  std::fstream f(path, std::ios::binary | std::ios::in | std::ios::out);
  ASSERT_TRUE(f) << path;
  f.seekp(static_cast<std::streamoff>(offset));
  const std::vector<char> bytes(count, static_cast<char>(value));
  f.write(bytes.data(), static_cast<std::streamsize>(count));
  ASSERT_TRUE(f) << path << " at " << offset;
}

// Expects `call` to throw std::runtime_error whose message names `path` (and `also`).
template <class Call>
void expect_runtime_error_naming(Call call, const std::string& path, const std::string& also = "") {
  try {
    call();
    ADD_FAILURE() << "no exception for " << path;
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    if (!also.empty()) {
      EXPECT_NE(what.find(also), std::string::npos) << what;
    }
  }
}

// The fields of a CSV row without quoting; a trailing comma ends an empty last field.
inline std::vector<std::string> split_csv_row(const std::string& row) {
  std::vector<std::string> fields;
  std::stringstream is(row);
  for (std::string field; std::getline(is, field, ',');) fields.push_back(field);
  if (!row.empty() && row.back() == ',') fields.emplace_back();
  return fields;
}

// The file address and size of the single chunk of a dataset, from HDF5 itself.
struct Extent {
  haddr_t address = HADDR_UNDEF;
  hsize_t size = 0;
};

inline Extent chunk_extent(const std::string& path, const std::string& dataset) {
  Extent extent;
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) return extent;
  const hid_t set = H5Dopen2(file, dataset.c_str(), H5P_DEFAULT);
  if (set >= 0) {
    const hid_t space = H5Dget_space(set);
    hsize_t chunks = 0;
    if (H5Dget_num_chunks(set, space, &chunks) >= 0 && chunks == 1) {
      unsigned filter_mask = 0;
      std::vector<hsize_t> offset(H5Sget_simple_extent_ndims(space));
      H5Dget_chunk_info(set, space, 0, offset.data(), &filter_mask, &extent.address, &extent.size);
    }
    H5Sclose(space);
    H5Dclose(set);
  }
  H5Fclose(file);
  return extent;
}

// Overwrites 64 bytes in the middle of the single (Fletcher32-checked) chunk of `dataset`.
inline void corrupt_dataset(const std::string& path, const std::string& dataset) {
  const Extent chunk = chunk_extent(path, dataset);
  ASSERT_NE(chunk.address, HADDR_UNDEF) << dataset;
  ASSERT_GE(chunk.size, 64u) << dataset;
  ASSERT_LE(chunk.address + chunk.size, std::filesystem::file_size(path)) << dataset;
  overwrite_bytes(path, chunk.address + chunk.size / 2 - 32, 64, 0xFF);
}

}  // namespace rollsim::testing
