// SPDX-License-Identifier: MIT
#include "io/vtk_writer.hpp"

#include <bit>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <set>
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

// The .vts arrays are copied as they lie in memory, and labelled so.
static_assert(std::endian::native == std::endian::little, "the .vts writer assumes little-endian");
static_assert(sizeof(Vec3) == 3 * sizeof(double), "a Vec3 array must be packed doubles");

// An array's values in the appended block, preceded there by their byte count.
struct RawArray {
  const char* bytes;
  std::uint64_t size;
};

template <class T>
RawArray raw_array(const Array3<T>& a) {
  return {reinterpret_cast<const char*>(a.data()), a.size() * sizeof(T)};
}

std::string extent(const Array3<Vec3>& nodes) {
  return "0 " + std::to_string(nodes.ni() - 1) + " 0 " + std::to_string(nodes.nj() - 1) + " 0 " +
         std::to_string(nodes.nk() - 1);
}

std::string appended_data_array(const std::string& name, int components, std::uint64_t offset) {
  return "        <DataArray type=\"Float64\" Name=\"" + name + "\" NumberOfComponents=\"" +
         std::to_string(components) + "\" format=\"appended\" offset=\"" + std::to_string(offset) +
         "\"/>\n";
}

// Names go into attributes unescaped, so only printable characters that need no escaping.
void check_array_name(const std::string& path,
                      const std::string& name,
                      std::set<std::string>& seen) {
  if (name.empty()) throw std::invalid_argument(path + ": a cell array has an empty name");
  for (char c : name) {
    if (c < ' ' || c > '~' || c == '"' || c == '&' || c == '<' || c == '>') {
      throw std::invalid_argument(path + ": cell array '" + name +
                                  "': name has a character that is not plain XML text");
    }
  }
  if (!seen.insert(name).second) {
    throw std::invalid_argument(path + ": cell array '" + name + "': name is repeated");
  }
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

void write_vts(const std::string& path,
               const Array3<Vec3>& nodes,
               const std::vector<VtsCellArray>& cells) {
  if (nodes.ni() < 2 || nodes.nj() < 2 || nodes.nk() < 2) {
    throw std::invalid_argument(path + ": a structured grid needs 2 nodes or more each way");
  }
  std::vector<RawArray> blocks{raw_array(nodes)};
  std::uint64_t offset = sizeof(std::uint64_t) + blocks.back().size;
  std::string cell_data;
  std::set<std::string> names;
  for (const VtsCellArray& a : cells) {
    check_array_name(path, a.name, names);
    std::visit(
        [&](const auto* values) {
          if (values->ni() != nodes.ni() - 1 || values->nj() != nodes.nj() - 1 ||
              values->nk() != nodes.nk() - 1) {
            throw std::invalid_argument(
                path + ": cell array '" + a.name + "': " + std::to_string(values->ni()) + " x " +
                std::to_string(values->nj()) + " x " + std::to_string(values->nk()) +
                " values, not one per cell of the grid");
          }
          blocks.push_back(raw_array(*values));
          const int components = static_cast<int>(sizeof(*values->data()) / sizeof(double));
          cell_data += appended_data_array(a.name, components, offset);
          offset += sizeof(std::uint64_t) + blocks.back().size;
        },
        a.values);
  }
  const std::string whole = extent(nodes);
  const std::string xml =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"StructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n"
      "  <StructuredGrid WholeExtent=\"" +
      whole + "\">\n    <Piece Extent=\"" + whole + "\">\n      <CellData>\n" + cell_data +
      "      </CellData>\n      <Points>\n" + appended_data_array("Points", 3, 0) +
      "      </Points>\n    </Piece>\n  </StructuredGrid>\n  <AppendedData encoding=\"raw\">\n   _";
  write_atomically(path, [&](const std::string& tmp) {
    std::ofstream os(tmp, std::ios::binary);
    os.write(xml.data(), static_cast<std::streamsize>(xml.size()));
    for (const RawArray& b : blocks) {
      os.write(reinterpret_cast<const char*>(&b.size), sizeof b.size);
      os.write(b.bytes, static_cast<std::streamsize>(b.size));
    }
    os << "\n  </AppendedData>\n</VTKFile>\n";
    if (!os) throw std::runtime_error(path + ": cannot write VTK file");
  });
}

}  // namespace rollsim::io
