// SPDX-License-Identifier: MIT
#include "io/vtk_writer.hpp"

#include <bit>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "io/atomic_file.hpp"

namespace rollsim::io {
namespace {

// Legacy VTK binary data is big-endian.
template <class T>
void put_big_endian(std::vector<char>& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::little) {
    for (std::size_t n = 0; n < sizeof(T) / 2; ++n) std::swap(bytes[n], bytes[sizeof(T) - 1 - n]);
  }
  out.insert(out.end(), bytes, bytes + sizeof(T));
}

void put_text(std::vector<char>& out, const std::string& text) {
  out.insert(out.end(), text.begin(), text.end());
}

void write_bytes(const std::string& path, const std::vector<char>& bytes) {
  write_atomically(path, [&](const std::string& tmp) {
    std::ofstream os(tmp, std::ios::binary);
    os.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!os) throw std::runtime_error(path + ": cannot write VTK file");
  });
}

void put_header(std::vector<char>& out, const std::string& title, int ni, int nj, int nk) {
  put_text(out, "# vtk DataFile Version 3.0\n" + title + "\nBINARY\nDATASET STRUCTURED_GRID\n");
  put_text(out,
           "DIMENSIONS " + std::to_string(ni) + " " + std::to_string(nj) + " " +
               std::to_string(nk) + "\n");
  put_text(out, "POINTS " + std::to_string(static_cast<long>(ni) * nj * nk) + " double\n");
}

}  // namespace

void write_vtk_volume(const std::string& path,
                      const Array3<Vec3>& x,
                      const Array3<double>& cell_volume) {
  std::vector<char> out;
  put_header(out, "rollsim C-O grid", x.ni(), x.nj(), x.nk());
  for (const Vec3& p : x) {
    for (int c = 0; c < 3; ++c) put_big_endian(out, p[c]);
  }
  put_text(out,
           "\nCELL_DATA " + std::to_string(cell_volume.size()) +
               "\nSCALARS volume double 1\nLOOKUP_TABLE default\n");
  for (double v : cell_volume) put_big_endian(out, v);
  put_text(out, "\n");
  write_bytes(path, out);
}

void write_vtk_surface(const std::string& path,
                       const Array3<Vec3>& x,
                       const grid::CoGridTopology& t,
                       const Array3<double>* surface_cp) {
  std::vector<char> out;
  put_header(out, "rollsim body surface and wake cut", x.ni(), x.nj(), 1);
  for (int j = 0; j < x.nj(); ++j) {
    for (int i = 0; i < x.ni(); ++i) {
      for (int c = 0; c < 3; ++c) put_big_endian(out, x(i, j, 0)[c]);
    }
  }
  put_text(out,
           "\nPOINT_DATA " + std::to_string(static_cast<long>(x.ni()) * x.nj()) +
               "\nSCALARS body int 1\nLOOKUP_TABLE default\n");
  for (int j = 0; j < x.nj(); ++j) {
    for (int i = 0; i < x.ni(); ++i)
      put_big_endian<std::int32_t>(out, t.is_wall_node(i, j) ? 1 : 0);
  }
  if (surface_cp != nullptr) {
    put_text(out,
             "\nCELL_DATA " + std::to_string(surface_cp->size()) +
                 "\nSCALARS Cp double 1\nLOOKUP_TABLE default\n");
    for (double cp : *surface_cp) put_big_endian(out, cp);
  }
  put_text(out, "\n");
  write_bytes(path, out);
}

}  // namespace rollsim::io
