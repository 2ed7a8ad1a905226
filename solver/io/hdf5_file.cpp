// SPDX-License-Identifier: MIT
#include "io/hdf5_file.hpp"

#include <algorithm>
#include <stdexcept>

namespace rollsim::io {
namespace {

// Messages from HDF5's own error stack would go to stderr; ours name the file instead.
void silence_hdf5_errors() {
  static const bool silenced = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)silenced;
}

constexpr hsize_t kChunkBytes = 1 << 20;

}  // namespace

Hdf5Handle& Hdf5Handle::operator=(Hdf5Handle&& o) noexcept {
  if (this != &o) {
    if (id_ >= 0 && closer_) closer_(id_);
    id_ = o.id_;
    closer_ = o.closer_;
    o.id_ = -1;
  }
  return *this;
}

Hdf5Handle::~Hdf5Handle() {
  if (id_ >= 0 && closer_) closer_(id_);
}

Hdf5File Hdf5File::create(const std::string& path) {
  silence_hdf5_errors();
  const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (id < 0) throw std::runtime_error(path + ": cannot create HDF5 file");
  return Hdf5File(path, Hdf5Handle(id, H5Fclose));
}

Hdf5File Hdf5File::open_read_only(const std::string& path) {
  silence_hdf5_errors();
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    throw std::runtime_error(path + ": not an HDF5 file (missing or corrupt)");
  }
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw std::runtime_error(path + ": cannot open HDF5 file");
  return Hdf5File(path, Hdf5Handle(id, H5Fclose));
}

void Hdf5File::fail(const std::string& what) const {
  throw std::runtime_error(path_ + ": " + what);
}

void Hdf5File::create_group(const std::string& name) {
  Hdf5Handle g(H5Gcreate2(id(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (g.get() < 0) fail("cannot create group " + name);
}

bool Hdf5File::has_object(const std::string& name) const {
  return H5Lexists(id(), name.c_str(), H5P_DEFAULT) > 0;
}

namespace {

void write_attr(const Hdf5File& f,
                const std::string& object,
                const std::string& name,
                hid_t type,
                const std::vector<hsize_t>& dims,
                const void* data) {
  Hdf5Handle space(dims.empty()
                       ? H5Screate(H5S_SCALAR)
                       : H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                   H5Sclose);
  Hdf5Handle attr(H5Acreate_by_name(f.id(),
                                    object.c_str(),
                                    name.c_str(),
                                    type,
                                    space.get(),
                                    H5P_DEFAULT,
                                    H5P_DEFAULT,
                                    H5P_DEFAULT),
                  H5Aclose);
  if (attr.get() < 0 || H5Awrite(attr.get(), type, data) < 0) {
    throw std::runtime_error(f.path() + ": cannot write attribute " + object + "@" + name);
  }
}

Hdf5Handle open_attr(const Hdf5File& f, const std::string& object, const std::string& name) {
  Hdf5Handle attr(H5Aopen_by_name(f.id(), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
                  H5Aclose);
  if (attr.get() < 0) {
    throw std::runtime_error(f.path() + ": attribute " + object + "@" + name + " is missing");
  }
  return attr;
}

hssize_t attr_points(const Hdf5File& f, const Hdf5Handle& attr, const std::string& label) {
  Hdf5Handle space(H5Aget_space(attr.get()), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n < 0) throw std::runtime_error(f.path() + ": attribute " + label + " is unreadable");
  return n;
}

}  // namespace

void Hdf5File::write_attribute(const std::string& object, const std::string& name, double value) {
  write_attr(*this, object, name, H5T_NATIVE_DOUBLE, {}, &value);
}

void Hdf5File::write_attribute(const std::string& object, const std::string& name, long value) {
  write_attr(*this, object, name, H5T_NATIVE_LONG, {}, &value);
}

void Hdf5File::write_attribute(const std::string& object,
                               const std::string& name,
                               const std::vector<long>& values) {
  write_attr(*this, object, name, H5T_NATIVE_LONG, {values.size()}, values.data());
}

void Hdf5File::write_attribute(const std::string& object,
                               const std::string& name,
                               const std::string& value) {
  // Variable-length UTF-8, the form h5py reads as str.
  Hdf5Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  const char* text = value.c_str();
  write_attr(*this, object, name, type.get(), {}, &text);
}

double Hdf5File::read_double_attribute(const std::string& object, const std::string& name) const {
  Hdf5Handle attr = open_attr(*this, object, name);
  if (attr_points(*this, attr, object + "@" + name) != 1)
    fail(object + "@" + name + " is not scalar");
  double value = 0.0;
  if (H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &value) < 0)
    fail("cannot read " + object + "@" + name);
  return value;
}

long Hdf5File::read_long_attribute(const std::string& object, const std::string& name) const {
  Hdf5Handle attr = open_attr(*this, object, name);
  if (attr_points(*this, attr, object + "@" + name) != 1)
    fail(object + "@" + name + " is not scalar");
  long value = 0;
  if (H5Aread(attr.get(), H5T_NATIVE_LONG, &value) < 0) fail("cannot read " + object + "@" + name);
  return value;
}

std::vector<long> Hdf5File::read_long_array_attribute(const std::string& object,
                                                      const std::string& name) const {
  Hdf5Handle attr = open_attr(*this, object, name);
  std::vector<long> values(attr_points(*this, attr, object + "@" + name));
  if (H5Aread(attr.get(), H5T_NATIVE_LONG, values.data()) < 0) {
    fail("cannot read " + object + "@" + name);
  }
  return values;
}

std::string Hdf5File::read_string_attribute(const std::string& object,
                                            const std::string& name) const {
  Hdf5Handle attr = open_attr(*this, object, name);
  Hdf5Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  char* text = nullptr;
  if (H5Aread(attr.get(), type.get(), &text) < 0 || text == nullptr) {
    fail("cannot read string " + object + "@" + name);
  }
  std::string value(text);
  H5free_memory(text);
  return value;
}

void Hdf5File::write_dataset(const std::string& name,
                             const std::vector<hsize_t>& shape,
                             const double* data) {
  const int rank = static_cast<int>(shape.size());
  Hdf5Handle space(H5Screate_simple(rank, shape.data(), nullptr), H5Sclose);
  Hdf5Handle plist(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  // Chunks of whole trailing rows, about 1 MiB, so a reader of one plane touches few chunks.
  std::vector<hsize_t> chunk(shape);
  hsize_t bytes = sizeof(double);
  for (int d = rank - 1; d >= 0; --d) {
    const hsize_t room = std::max<hsize_t>(1, kChunkBytes / bytes);
    chunk[d] = std::max<hsize_t>(1, std::min(shape[d], room));
    bytes *= chunk[d];
  }
  bool any_empty = false;
  for (hsize_t s : shape) any_empty = any_empty || s == 0;
  if (!any_empty &&
      (H5Pset_chunk(plist.get(), rank, chunk.data()) < 0 || H5Pset_fletcher32(plist.get()) < 0)) {
    fail("cannot set chunking and the Fletcher32 checksum for dataset " + name);
  }
  Hdf5Handle set(
      H5Dcreate2(
          id(), name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, plist.get(), H5P_DEFAULT),
      H5Dclose);
  if (set.get() < 0) fail("cannot create dataset " + name);
  if (!any_empty &&
      H5Dwrite(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) {
    fail("cannot write dataset " + name);
  }
}

std::vector<double> Hdf5File::read_dataset(const std::string& name,
                                           std::vector<hsize_t>& shape) const {
  Hdf5Handle set(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (set.get() < 0) fail("dataset " + name + " is missing");
  Hdf5Handle space(H5Dget_space(set.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) fail("dataset " + name + " has no readable shape");
  shape.assign(rank, 0);
  H5Sget_simple_extent_dims(space.get(), shape.data(), nullptr);
  hsize_t n = 1;
  for (hsize_t s : shape) n *= s;
  std::vector<double> values(n);
  // A Fletcher32 mismatch makes this read fail: a corrupt file is reported, not used.
  if (n > 0 &&
      H5Dread(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    fail("dataset " + name + " cannot be read (checksum mismatch or truncated file)");
  }
  return values;
}

void Hdf5File::flush() {
  if (H5Fflush(id(), H5F_SCOPE_GLOBAL) < 0) fail("cannot flush");
}

void Hdf5File::require_layout_version(const std::string& kind, long supported) const {
  const long version = read_long_attribute("/", "layout_version");
  if (version != supported) {
    throw std::runtime_error(path_ + ": " + kind + " layout_version " + std::to_string(version) +
                             " is not the supported " + std::to_string(supported));
  }
}

}  // namespace rollsim::io
