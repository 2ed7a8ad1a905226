// SPDX-License-Identifier: MIT
#include "io/hdf5_file.hpp"

#include <algorithm>
#include <stdexcept>

#include "io/atomic_file.hpp"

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
  // The HDF5 1.8 format: its object headers, and so the attributes in them, carry checksums, so
  // a damaged header is reported like damaged data. Any HDF5 since 1.8 (h5py, h5dump) reads it.
  Hdf5Handle access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (access.get() < 0 || H5Pset_libver_bounds(access.get(), H5F_LIBVER_V18, H5F_LIBVER_V18) < 0) {
    throw std::runtime_error(path + ": cannot select the HDF5 1.8 file format");
  }
  const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.get());
  if (id < 0) throw std::runtime_error(path + ": cannot create HDF5 file");
  return Hdf5File(path, Hdf5Handle(id, H5Fclose));
}

Hdf5File Hdf5File::open_read_only(const std::string& path) {
  silence_hdf5_errors();
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    throw std::runtime_error(path + ": not an HDF5 file (missing or corrupt)");
  }
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw std::runtime_error(path + ": cannot open HDF5 file (truncated or damaged)");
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
    // A damaged object header (its checksum fails) hides the attribute too; say which it is.
    const bool missing = H5Aexists_by_name(f.id(), object.c_str(), name.c_str(), H5P_DEFAULT) == 0;
    throw std::runtime_error(f.path() + ": attribute " + object + "@" + name +
                             (missing ? " is missing" : " cannot be read (damaged file)"));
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

namespace {

// The two element types of rollsim's datasets: as stored, in memory, and the class a reader
// requires.
struct ElementType {
  hid_t file;
  hid_t memory;
  H5T_class_t type_class;
  const char* label;
};

ElementType float64() { return {H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, H5T_FLOAT, "float64"}; }
ElementType int64() { return {H5T_STD_I64LE, H5T_NATIVE_LONG, H5T_INTEGER, "int64"}; }

void write_typed_dataset(const Hdf5File& f,
                         const std::string& name,
                         const std::vector<hsize_t>& shape,
                         const ElementType& type,
                         const void* data) {
  const auto fail = [&](const std::string& what) {
    throw std::runtime_error(f.path() + ": " + what + " " + name);
  };
  const int rank = static_cast<int>(shape.size());
  Hdf5Handle space(H5Screate_simple(rank, shape.data(), nullptr), H5Sclose);
  Hdf5Handle plist(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  // Chunks of whole trailing rows, about 1 MiB, so a reader of one plane touches few chunks.
  std::vector<hsize_t> chunk(shape);
  hsize_t bytes = H5Tget_size(type.file);
  for (int d = rank - 1; d >= 0; --d) {
    const hsize_t room = std::max<hsize_t>(1, kChunkBytes / bytes);
    chunk[d] = std::max<hsize_t>(1, std::min(shape[d], room));
    bytes *= chunk[d];
  }
  bool any_empty = false;
  for (hsize_t s : shape) any_empty = any_empty || s == 0;
  if (!any_empty &&
      (H5Pset_chunk(plist.get(), rank, chunk.data()) < 0 || H5Pset_fletcher32(plist.get()) < 0)) {
    fail("cannot set chunking and the Fletcher32 checksum for dataset");
  }
  Hdf5Handle set(
      H5Dcreate2(
          f.id(), name.c_str(), type.file, space.get(), H5P_DEFAULT, plist.get(), H5P_DEFAULT),
      H5Dclose);
  if (set.get() < 0) fail("cannot create dataset");
  if (!any_empty && H5Dwrite(set.get(), type.memory, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) {
    fail("cannot write dataset");
  }
}

template <class T>
std::vector<T> read_typed_dataset(const Hdf5File& f,
                                  const std::string& name,
                                  const ElementType& type,
                                  std::vector<hsize_t>& shape) {
  const auto fail = [&](const std::string& what) {
    throw std::runtime_error(f.path() + ": dataset " + name + " " + what);
  };
  Hdf5Handle set(H5Dopen2(f.id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (set.get() < 0) fail("is missing");
  Hdf5Handle stored(H5Dget_type(set.get()), H5Tclose);
  if (H5Tget_class(stored.get()) != type.type_class) fail(std::string("is not ") + type.label);
  Hdf5Handle space(H5Dget_space(set.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) fail("has no readable shape");
  shape.assign(rank, 0);
  H5Sget_simple_extent_dims(space.get(), shape.data(), nullptr);
  hsize_t n = 1;
  for (hsize_t s : shape) n *= s;
  std::vector<T> values(n);
  // A Fletcher32 mismatch makes this read fail: a corrupt file is reported, not used.
  if (n > 0 && H5Dread(set.get(), type.memory, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    fail("cannot be read (checksum mismatch or truncated file)");
  }
  return values;
}

}  // namespace

void Hdf5File::write_dataset(const std::string& name,
                             const std::vector<hsize_t>& shape,
                             const double* data) {
  write_typed_dataset(*this, name, shape, float64(), data);
}

void Hdf5File::write_dataset(const std::string& name,
                             const std::vector<hsize_t>& shape,
                             const long* data) {
  write_typed_dataset(*this, name, shape, int64(), data);
}

std::vector<double> Hdf5File::read_dataset(const std::string& name,
                                           std::vector<hsize_t>& shape) const {
  return read_typed_dataset<double>(*this, name, float64(), shape);
}

std::vector<long> Hdf5File::read_long_dataset(const std::string& name,
                                              std::vector<hsize_t>& shape) const {
  return read_typed_dataset<long>(*this, name, int64(), shape);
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

void write_hdf5_atomically(const std::string& path,
                           long layout_version,
                           const std::string& kind,
                           const std::function<void(Hdf5File&)>& write) {
  write_atomically(path, [&](const std::string& tmp) {
    Hdf5File f = Hdf5File::create(tmp);
    f.write_attribute("/", "layout_version", layout_version);
    f.write_attribute("/", "kind", kind);
    write(f);
    f.flush();
  });
}

}  // namespace rollsim::io
