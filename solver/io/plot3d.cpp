// SPDX-License-Identifier: MIT
#include "io/plot3d.hpp"

#include <bit>
#include <cstdint>
#include <fstream>
#include <stdexcept>

#include "io/atomic_file.hpp"

namespace rollsim::io {
namespace {

static_assert(std::endian::native == std::endian::little,
              "PLOT3D files are written little-endian in native order");

class RecordWriter {
 public:
  explicit RecordWriter(std::ofstream& os) : os_(os) {}
  template <class T>
  void record(const std::vector<T>& values) {
    // Fortran readers take the record length as a signed 32-bit integer.
    if (values.size() * sizeof(T) > static_cast<std::size_t>(INT32_MAX)) {
      throw std::runtime_error("PLOT3D: a block of more than 2 GiB does not fit one record");
    }
    const auto bytes = static_cast<std::uint32_t>(values.size() * sizeof(T));
    os_.write(reinterpret_cast<const char*>(&bytes), sizeof bytes);
    os_.write(reinterpret_cast<const char*>(values.data()), bytes);
    os_.write(reinterpret_cast<const char*>(&bytes), sizeof bytes);
  }

 private:
  std::ofstream& os_;
};

class RecordReader {
 public:
  RecordReader(std::ifstream& is, const std::string& path) : is_(is), path_(path) {}
  template <class T>
  std::vector<T> record(const char* what) {
    std::uint32_t head = 0;
    std::uint32_t tail = 0;
    is_.read(reinterpret_cast<char*>(&head), sizeof head);
    if (!is_ || head % sizeof(T) != 0) fail(what, "bad record length");
    std::vector<T> values(head / sizeof(T));
    is_.read(reinterpret_cast<char*>(values.data()), head);
    is_.read(reinterpret_cast<char*>(&tail), sizeof tail);
    if (!is_ || tail != head) fail(what, "truncated or mismatched record markers");
    return values;
  }
  [[noreturn]] void fail(const char* what, const char* problem) const {
    throw std::runtime_error(path_ + ": PLOT3D " + what + ": " + problem);
  }

 private:
  std::ifstream& is_;
  const std::string& path_;
};

}  // namespace

void write_plot3d(const std::string& path, const std::vector<const Array3<Vec3>*>& blocks) {
  write_atomically(path, [&](const std::string& tmp) {
    std::ofstream os(tmp, std::ios::binary);
    RecordWriter w(os);
    w.record(std::vector<std::int32_t>{static_cast<std::int32_t>(blocks.size())});
    std::vector<std::int32_t> dims;
    for (const Array3<Vec3>* b : blocks) dims.insert(dims.end(), {b->ni(), b->nj(), b->nk()});
    w.record(dims);
    for (const Array3<Vec3>* b : blocks) {
      std::vector<double> xyz(3 * b->size());
      for (int c = 0; c < 3; ++c) {
        for (std::size_t n = 0; n < b->size(); ++n) xyz[c * b->size() + n] = b->data()[n][c];
      }
      w.record(xyz);
    }
    if (!os) throw std::runtime_error(path + ": cannot write PLOT3D file");
  });
}

std::vector<Array3<Vec3>> read_plot3d(const std::string& path) {
  std::ifstream is(path, std::ios::binary);
  if (!is) throw std::runtime_error(path + ": cannot open PLOT3D file");
  RecordReader r(is, path);
  const std::vector<std::int32_t> count = r.record<std::int32_t>("block count");
  if (count.size() != 1 || count[0] < 1) r.fail("block count", "not one positive integer");
  const std::vector<std::int32_t> dims = r.record<std::int32_t>("dimensions");
  if (dims.size() != 3 * static_cast<std::size_t>(count[0]))
    r.fail("dimensions", "not 3 per block");
  std::vector<Array3<Vec3>> blocks;
  for (int b = 0; b < count[0]; ++b) {
    Array3<Vec3> x(dims[3 * b], dims[3 * b + 1], dims[3 * b + 2], Vec3::Zero());
    const std::vector<double> xyz = r.record<double>("coordinates");
    if (xyz.size() != 3 * x.size()) r.fail("coordinates", "size does not match the dimensions");
    for (int c = 0; c < 3; ++c) {
      for (std::size_t n = 0; n < x.size(); ++n) x.data()[n][c] = xyz[c * x.size() + n];
    }
    blocks.push_back(std::move(x));
  }
  return blocks;
}

}  // namespace rollsim::io
