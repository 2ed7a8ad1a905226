// SPDX-License-Identifier: MIT
// Thin RAII wrappers over the HDF5 C API, with errors turned into exceptions that name the file
// and the object. Only what rollsim's files need: groups, scalar and string attributes, and
// chunked float64 and int64 datasets with the Fletcher32 checksum filter.
#pragma once

#include <hdf5.h>

#include <functional>
#include <string>
#include <vector>

namespace rollsim::io {

class Hdf5Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Hdf5Handle() = default;
  Hdf5Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Hdf5Handle(const Hdf5Handle&) = delete;
  Hdf5Handle& operator=(const Hdf5Handle&) = delete;
  Hdf5Handle(Hdf5Handle&& o) noexcept : id_(o.id_), closer_(o.closer_) { o.id_ = -1; }
  Hdf5Handle& operator=(Hdf5Handle&& o) noexcept;
  ~Hdf5Handle();
  hid_t get() const { return id_; }

 private:
  hid_t id_ = -1;
  Closer closer_ = nullptr;
};

class Hdf5File {
 public:
  // Creates (truncating) or opens read-only; throws std::runtime_error naming the path.
  static Hdf5File create(const std::string& path);
  static Hdf5File open_read_only(const std::string& path);

  const std::string& path() const { return path_; }
  hid_t id() const { return file_.get(); }

  void create_group(const std::string& name);
  bool has_object(const std::string& name) const;

  void write_attribute(const std::string& object, const std::string& name, double value);
  void write_attribute(const std::string& object, const std::string& name, long value);
  void write_attribute(const std::string& object,
                       const std::string& name,
                       const std::string& value);
  void write_attribute(const std::string& object,
                       const std::string& name,
                       const std::vector<long>& values);
  double read_double_attribute(const std::string& object, const std::string& name) const;
  long read_long_attribute(const std::string& object, const std::string& name) const;
  std::string read_string_attribute(const std::string& object, const std::string& name) const;
  std::vector<long> read_long_array_attribute(const std::string& object,
                                              const std::string& name) const;

  // Row-major dataset of the given shape, float64 or int64; chunked, Fletcher32-checked (a
  // dataset with no elements is stored without chunks). Reading checks the stored type's class,
  // so an integer is never read from a float dataset or the reverse.
  void write_dataset(const std::string& name,
                     const std::vector<hsize_t>& shape,
                     const double* data);
  void write_dataset(const std::string& name, const std::vector<hsize_t>& shape, const long* data);
  std::vector<double> read_dataset(const std::string& name, std::vector<hsize_t>& shape) const;
  std::vector<long> read_long_dataset(const std::string& name, std::vector<hsize_t>& shape) const;

  void flush();

  // Throws std::runtime_error naming the file unless the root's layout_version attribute is
  // `supported` ("<path>: <kind> layout_version 2 is not the supported 1").
  void require_layout_version(const std::string& kind, long supported) const;

 private:
  Hdf5File(std::string path, Hdf5Handle file) : path_(std::move(path)), file_(std::move(file)) {}
  [[noreturn]] void fail(const std::string& what) const;

  std::string path_;
  Hdf5Handle file_;
};

// A rollsim file written atomically (write_atomically): the root's layout_version and kind, then
// what `write` adds, flushed before the file is closed and renamed into place.
void write_hdf5_atomically(const std::string& path,
                           long layout_version,
                           const std::string& kind,
                           const std::function<void(Hdf5File& file)>& write);

}  // namespace rollsim::io
