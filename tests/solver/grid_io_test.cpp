// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>
#include <hdf5.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "grid/c_o_grid.hpp"
#include "grid/deformation.hpp"
#include "grid/grid_spec.hpp"
#include "grid/metrics.hpp"
#include "io/grid_hdf5.hpp"
#include "io/plot3d.hpp"
#include "io/pvd_collection.hpp"
#include "io/vtk_writer.hpp"
#include "scratch_files.hpp"

namespace rollsim::io {
namespace {

namespace fs = std::filesystem;
using testing::corrupt_dataset;
using testing::expect_runtime_error_naming;
using testing::overwrite_bytes;
using testing::ScratchDirectory;

std::vector<char> read_bytes(const std::string& path) {
  std::ifstream is(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(is), std::istreambuf_iterator<char>()};
}

bool bitwise_equal(const Array3<Vec3>& a, const Array3<Vec3>& b) {
  return a.ni() == b.ni() && a.nj() == b.nj() && a.nk() == b.nk() &&
         std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

// The coarse grid with non-default settings everywhere, deflected by 7.5 deg.
GridFile deflected_coarse_grid() {
  grid::GridSpec spec = grid::grid_preset("coarse");
  spec.farfield_upstream = 7.5;
  spec.wake_length = 6.0;
  spec.apex_spacing = 0.45;
  spec.trailing_edge_spacing = 0.55;
  spec.junction_blend_start = 0.67;
  spec.junction_blend_end = 0.82;
  grid::ElevonSpec elevon;
  elevon.hinge_x = 0.88;
  elevon.transition_start = 0.15;
  elevon.transition_width = 0.12;
  elevon.volume_decay = 0.35;
  elevon.wake_decay = 0.2;
  GridFile file{grid::generate_c_o_grid(spec), elevon, 7.5};
  const grid::ElevonDeformation deformation(file.grid, elevon);
  Array3<Vec3> deformed;
  deformation.deform(7.5, deformed);
  file.grid.nodes = std::move(deformed);
  return file;
}

TEST(GridHdf5, RoundTripOfADeflectedGridIsExact) {
  const ScratchDirectory dir;
  const std::string path = dir.file("coarse.h5");
  const GridFile written = deflected_coarse_grid();
  // The deflection moved nodes, so the file does not just hold the generator's output.
  ASSERT_FALSE(written.grid.nodes == grid::generate_c_o_grid(written.grid.spec).nodes);
  write_grid_hdf5(path, written);
  const GridFile read = read_grid_hdf5(path);

  EXPECT_TRUE(read.grid.nodes == written.grid.nodes);
  EXPECT_TRUE(bitwise_equal(read.grid.nodes, written.grid.nodes));
  EXPECT_EQ(read.grid.station_x, written.grid.station_x);
  EXPECT_EQ(read.grid.level_tau, written.grid.level_tau);

  EXPECT_TRUE(read.grid.spec == written.grid.spec);
  EXPECT_TRUE(read.grid.topology == written.grid.topology);
  EXPECT_TRUE(read.elevon == written.elevon);
  EXPECT_EQ(read.delta_deg, 7.5);

  // Written atomically: the temporary file is gone.
  int entries = 0;
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    ++entries;
    EXPECT_EQ(entry.path().filename(), "coarse.h5");
  }
  EXPECT_EQ(entries, 1);
}

class CorruptDataset : public ::testing::TestWithParam<const char*> {};

TEST_P(CorruptDataset, IsReportedNamingFileAndDataset) {
  const ScratchDirectory dir;
  const std::string path = dir.file("corrupt.h5");
  write_grid_hdf5(path, deflected_coarse_grid());
  const std::string dataset = GetParam();
  corrupt_dataset(path, dataset);
  expect_runtime_error_naming([&] { read_grid_hdf5(path); }, path, dataset);
}

INSTANTIATE_TEST_SUITE_P(
    GridHdf5,
    CorruptDataset,
    ::testing::Values("/grid/x", "/grid/y", "/grid/z", "/grid/station_x", "/grid/level_tau"));

TEST(GridHdf5, CorruptionSpreadThroughTheFileIsReported) {
  const ScratchDirectory dir;
  const std::string path = dir.file("spread.h5");
  write_grid_hdf5(path, deflected_coarse_grid());
  const std::uintmax_t size = fs::file_size(path);
  ASSERT_GT(size, 10000u);
  for (int n = 0; n < 8; ++n) {
    const std::uintmax_t offset = size / 5 + n * (3 * size / 5 - 64) / 7;
    overwrite_bytes(path, offset, 64, 0xFF);
  }
  expect_runtime_error_naming([&] { read_grid_hdf5(path); }, path);
}

TEST(GridHdf5, MissingFileIsReportedNamingIt) {
  const ScratchDirectory dir;
  const std::string path = dir.file("does_not_exist.h5");
  expect_runtime_error_naming([&] { read_grid_hdf5(path); }, path);
}

TEST(GridHdf5, FileThatIsNotHdf5IsReportedNamingIt) {
  const ScratchDirectory dir;
  const std::string path = dir.file("text.h5");
  std::ofstream(path) << "not an HDF5 file\n";
  expect_runtime_error_naming([&] { read_grid_hdf5(path); }, path);
}

TEST(GridHdf5, OtherLayoutVersionIsRefused) {
  const ScratchDirectory dir;
  const std::string path = dir.file("future.h5");
  write_grid_hdf5(path, deflected_coarse_grid());
  {
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    const hid_t attr = H5Aopen(file, "layout_version", H5P_DEFAULT);
    ASSERT_GE(attr, 0);
    const long future = kGridLayoutVersion + 1;
    EXPECT_GE(H5Awrite(attr, H5T_NATIVE_LONG, &future), 0);
    H5Aclose(attr);
    H5Fclose(file);
  }
  expect_runtime_error_naming([&] { read_grid_hdf5(path); }, path, "layout_version");
}

TEST(Plot3d, RoundTripOfOneBlockIsExactAndTheRecordsHaveTheirSizes) {
  const ScratchDirectory dir;
  const std::string path = dir.file("grid.xyz");
  const Array3<Vec3> nodes = deflected_coarse_grid().grid.nodes;
  write_plot3d(path, {&nodes});
  const std::vector<Array3<Vec3>> blocks = read_plot3d(path);
  ASSERT_EQ(blocks.size(), 1u);
  EXPECT_TRUE(blocks[0] == nodes);
  EXPECT_TRUE(bitwise_equal(blocks[0], nodes));
  const std::uintmax_t n = nodes.size();
  EXPECT_EQ(fs::file_size(path), (4 + 4 + 4) + (4 + 12 + 4) + (4 + 24 * n + 4));

  // The records: count 1, the dimensions, then all x, all y, all z (Fortran order).
  const std::vector<char> bytes = read_bytes(path);
  auto int_at = [&](std::size_t offset) {
    std::int32_t v = 0;
    std::memcpy(&v, bytes.data() + offset, sizeof v);
    return v;
  };
  EXPECT_EQ(int_at(0), 4);
  EXPECT_EQ(int_at(4), 1);
  EXPECT_EQ(int_at(8), 4);
  EXPECT_EQ(int_at(12), 12);
  EXPECT_EQ(int_at(16), nodes.ni());
  EXPECT_EQ(int_at(20), nodes.nj());
  EXPECT_EQ(int_at(24), nodes.nk());
  EXPECT_EQ(int_at(28), 12);
  EXPECT_EQ(int_at(32), static_cast<std::int32_t>(24 * n));
  double y1 = 0.0;
  std::memcpy(&y1, bytes.data() + 36 + 8 * (n + 1), sizeof y1);
  EXPECT_EQ(y1, nodes.data()[1].y());
}

TEST(Plot3d, TruncatedFileIsReportedNamingIt) {
  const ScratchDirectory dir;
  const std::string path = dir.file("short.xyz");
  const Array3<Vec3> nodes = grid::generate_c_o_grid(grid::grid_preset("tiny")).nodes;
  write_plot3d(path, {&nodes});
  fs::resize_file(path, fs::file_size(path) - 8);
  expect_runtime_error_naming([&] { read_plot3d(path); }, path);
}

// A legacy VTK file: the ASCII lines up to and including POINTS, and where the binary starts.
struct VtkHeader {
  std::vector<std::string> lines;
  std::size_t data_offset = 0;
};

VtkHeader parse_vtk_header(const std::vector<char>& bytes) {
  VtkHeader h;
  std::size_t pos = 0;
  while (pos < bytes.size()) {
    std::size_t end = pos;
    while (end < bytes.size() && bytes[end] != '\n') ++end;
    h.lines.emplace_back(bytes.data() + pos, bytes.data() + end);
    pos = end + 1;
    if (h.lines.back().rfind("POINTS", 0) == 0 || h.lines.size() > 10) break;
  }
  h.data_offset = pos;
  return h;
}

template <class T>
T big_endian_at(const std::vector<char>& bytes, std::size_t offset) {
  char raw[sizeof(T)];
  std::memcpy(raw, bytes.data() + offset, sizeof(T));
  if constexpr (std::endian::native == std::endian::little) {
    for (std::size_t n = 0; n < sizeof(T) / 2; ++n) std::swap(raw[n], raw[sizeof(T) - 1 - n]);
  }
  T value;
  std::memcpy(&value, raw, sizeof(T));
  return value;
}

std::string text_at(const std::vector<char>& bytes, std::size_t offset, std::size_t count) {
  if (offset > bytes.size()) return {};
  return std::string(bytes.data() + offset, std::min(count, bytes.size() - offset));
}

class Vtk : public ::testing::Test {
 protected:
  Vtk() : grid_(grid::generate_c_o_grid(grid::grid_preset("tiny"))) {}
  grid::CoGrid grid_;
  ScratchDirectory dir_;
};

TEST_F(Vtk, VolumeFileHasHeaderPointsAndCellVolumes) {
  const std::string path = dir_.file("volume.vtk");
  const Array3<Vec3>& x = grid_.nodes;
  const Array3<double> volume = grid::compute_metrics(x).volume;
  write_vtk_volume(path, x, volume);
  const std::vector<char> bytes = read_bytes(path);
  const VtkHeader h = parse_vtk_header(bytes);
  ASSERT_EQ(h.lines.size(), 6u);
  EXPECT_EQ(h.lines[0], "# vtk DataFile Version 3.0");
  EXPECT_EQ(h.lines[2], "BINARY");
  EXPECT_EQ(h.lines[3], "DATASET STRUCTURED_GRID");
  EXPECT_EQ(h.lines[4], "DIMENSIONS 10 17 7");
  const std::size_t n = x.size();
  EXPECT_EQ(h.lines[5], "POINTS " + std::to_string(n) + " double");

  // Points, i fastest, big-endian.
  for (std::size_t p = 0; p < n; ++p) {
    for (int c = 0; c < 3; ++c) {
      ASSERT_EQ(big_endian_at<double>(bytes, h.data_offset + 24 * p + 8 * c), x.data()[p][c])
          << "point " << p << " component " << c;
    }
  }
  const std::size_t after_points = h.data_offset + 24 * n;
  const std::string cell_data = "\nCELL_DATA " + std::to_string(volume.size()) +
                                "\nSCALARS volume double 1\nLOOKUP_TABLE default\n";
  EXPECT_EQ(volume.size(), 864u);
  ASSERT_EQ(text_at(bytes, after_points, cell_data.size()), cell_data);
  const std::size_t values = after_points + cell_data.size();
  for (std::size_t c = 0; c < volume.size(); ++c) {
    ASSERT_EQ(big_endian_at<double>(bytes, values + 8 * c), volume.data()[c]) << "cell " << c;
  }
  EXPECT_EQ(bytes.size(), values + 8 * volume.size() + 1);
  EXPECT_EQ(bytes.back(), '\n');
}

TEST_F(Vtk, SurfaceFileHasTheBodyLevelAndTheWallFlag) {
  const std::string path = dir_.file("surface.vtk");
  const Array3<Vec3>& x = grid_.nodes;
  const grid::CoGridTopology& t = grid_.topology;
  write_vtk_surface(path, x, t);
  const std::vector<char> bytes = read_bytes(path);
  const VtkHeader h = parse_vtk_header(bytes);
  ASSERT_EQ(h.lines.size(), 6u);
  EXPECT_EQ(h.lines[0], "# vtk DataFile Version 3.0");
  EXPECT_EQ(h.lines[2], "BINARY");
  EXPECT_EQ(h.lines[3], "DATASET STRUCTURED_GRID");
  EXPECT_EQ(h.lines[4], "DIMENSIONS 10 17 1");
  const std::size_t n = static_cast<std::size_t>(x.ni()) * x.nj();
  EXPECT_EQ(h.lines[5], "POINTS " + std::to_string(n) + " double");

  std::size_t p = 0;
  for (int j = 0; j < x.nj(); ++j) {
    for (int i = 0; i < x.ni(); ++i, ++p) {
      for (int c = 0; c < 3; ++c) {
        ASSERT_EQ(big_endian_at<double>(bytes, h.data_offset + 24 * p + 8 * c), x(i, j, 0)[c])
            << "node " << i << " " << j;
      }
    }
  }
  const std::size_t after_points = h.data_offset + 24 * n;
  const std::string point_data =
      "\nPOINT_DATA " + std::to_string(n) + "\nSCALARS body int 1\nLOOKUP_TABLE default\n";
  ASSERT_EQ(text_at(bytes, after_points, point_data.size()), point_data);
  const std::size_t values = after_points + point_data.size();
  int wall = 0;
  int cut = 0;
  p = 0;
  for (int j = 0; j < x.nj(); ++j) {
    for (int i = 0; i < x.ni(); ++i, ++p) {
      const std::int32_t flag = big_endian_at<std::int32_t>(bytes, values + 4 * p);
      ASSERT_EQ(flag, t.is_wall_node(i, j) ? 1 : 0) << "node " << i << " " << j;
      (flag == 1 ? wall : cut) += 1;
    }
  }
  // Both kinds occur: the wing and sting, and the wake cut behind the trailing edge.
  EXPECT_GT(wall, 0);
  EXPECT_GT(cut, 0);
  EXPECT_EQ(bytes.size(), values + 4 * n + 1);
  EXPECT_EQ(bytes.back(), '\n');
}

template <class T>
T native_at(const std::vector<char>& bytes, std::size_t offset) {
  T value;
  std::memcpy(&value, bytes.data() + offset, sizeof(T));
  return value;
}

// A scalar and a vector cell field that differ in every cell and component.
struct KnownCellFields {
  explicit KnownCellFields(const Array3<Vec3>& nodes)
      : scalar(nodes.ni() - 1, nodes.nj() - 1, nodes.nk() - 1, 0.0),
        vector(nodes.ni() - 1, nodes.nj() - 1, nodes.nk() - 1, Vec3::Zero()) {
    for (int k = 0; k < scalar.nk(); ++k) {
      for (int j = 0; j < scalar.nj(); ++j) {
        for (int i = 0; i < scalar.ni(); ++i) {
          scalar(i, j, k) = i + 100.0 * j + 1e4 * k;
          vector(i, j, k) = Vec3(i + 0.25, -j - 0.5, 0.125 * k);
        }
      }
    }
  }
  Array3<double> scalar;
  Array3<Vec3> vector;
};

TEST_F(Vtk, StructuredGridXmlHasPointsAndCellArraysAtTheirOffsets) {
  const std::string path = dir_.file("flow.vts");
  const Array3<Vec3>& x = grid_.nodes;
  const KnownCellFields f(x);
  write_vts(path, x, {{"scalar", &f.scalar}, {"vector", &f.vector}});
  const std::vector<char> bytes = read_bytes(path);
  const std::string start = "<AppendedData encoding=\"raw\">\n   _";
  const std::string text(bytes.begin(), bytes.end());
  const std::size_t appended = text.find(start);
  ASSERT_NE(appended, std::string::npos);
  const std::size_t base = appended + start.size();

  // Each block is its UInt64 byte count, then its doubles: points, then the arrays in order.
  const std::size_t points = 24 * x.size();
  const std::size_t cells = f.scalar.size();
  EXPECT_EQ(cells, 864u);
  const std::size_t scalar_at = 8 + points;
  const std::size_t vector_at = scalar_at + 8 + 8 * cells;
  const auto array = [](const std::string& name, int components, std::size_t offset) {
    return "        <DataArray type=\"Float64\" Name=\"" + name + "\" NumberOfComponents=\"" +
           std::to_string(components) + "\" format=\"appended\" offset=\"" +
           std::to_string(offset) + "\"/>\n";
  };
  EXPECT_EQ(text.substr(0, appended),
            "<?xml version=\"1.0\"?>\n"
            "<VTKFile type=\"StructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
            "header_type=\"UInt64\">\n"
            "  <StructuredGrid WholeExtent=\"0 9 0 16 0 6\">\n"
            "    <Piece Extent=\"0 9 0 16 0 6\">\n"
            "      <CellData>\n" +
                array("scalar", 1, scalar_at) + array("vector", 3, vector_at) +
                "      </CellData>\n"
                "      <Points>\n" +
                array("Points", 3, 0) +
                "      </Points>\n"
                "    </Piece>\n"
                "  </StructuredGrid>\n  ");

  ASSERT_EQ(native_at<std::uint64_t>(bytes, base), points);
  for (std::size_t p = 0; p < x.size(); ++p) {
    for (int c = 0; c < 3; ++c) {
      ASSERT_EQ(native_at<double>(bytes, base + 8 + 24 * p + 8 * c), x.data()[p][c]) << p;
    }
  }
  ASSERT_EQ(native_at<std::uint64_t>(bytes, base + scalar_at), 8 * cells);
  ASSERT_EQ(native_at<std::uint64_t>(bytes, base + vector_at), 24 * cells);
  for (std::size_t n = 0; n < cells; ++n) {
    ASSERT_EQ(native_at<double>(bytes, base + scalar_at + 8 + 8 * n), f.scalar.data()[n]) << n;
    for (int c = 0; c < 3; ++c) {
      ASSERT_EQ(native_at<double>(bytes, base + vector_at + 8 + 24 * n + 8 * c),
                f.vector.data()[n][c])
          << n;
    }
  }
  EXPECT_EQ(text.substr(base + vector_at + 8 + 24 * cells), "\n  </AppendedData>\n</VTKFile>\n");
}

TEST_F(Vtk, StructuredGridRefusesArraysNotOnePerCellAndBadNames) {
  const std::string path = dir_.file("bad.vts");
  const Array3<Vec3>& x = grid_.nodes;
  const KnownCellFields f(x);
  const Array3<double> nodal(x.ni(), x.nj(), x.nk(), 0.0);
  const auto refused = [&](const std::vector<VtsCellArray>& cells, const std::string& message) {
    try {
      write_vts(path, x, cells);
      ADD_FAILURE() << "accepted: " << message;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(path));
  };
  refused({{"scalar", &f.scalar}, {"nodal", &nodal}}, "'nodal': 10 x 17 x 7 values");
  refused({{"scalar", &f.scalar}, {"scalar", &f.vector}}, "'scalar': name is repeated");
  refused({{"a\"b", &f.scalar}}, "not plain XML text");
  refused({{"", &f.scalar}}, "a cell array has an empty name");
}

TEST(Pvd, EntriesReadBackAndAStepWrittenAgainIsListedOnce) {
  const ScratchDirectory dir;
  const std::string path = dir.file("solution.pvd");
  EXPECT_TRUE(read_pvd(path).empty());  // no file yet
  add_to_pvd(path, {20.0, "b.vts"});
  add_to_pvd(path, {0.1, "a.vts"});
  add_to_pvd(path, {12.5, "c.vts"});
  add_to_pvd(path, {20.0, "b.vts"});  // a resumed run writes b again
  const std::vector<PvdEntry> expected{{0.1, "a.vts"}, {12.5, "c.vts"}, {20.0, "b.vts"}};
  EXPECT_EQ(read_pvd(path), expected);
  const std::vector<char> bytes = read_bytes(path);
  EXPECT_EQ(std::string(bytes.begin(), bytes.end()),
            "<?xml version=\"1.0\"?>\n"
            "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
            "  <Collection>\n"
            "    <DataSet timestep=\"0.1\" group=\"\" part=\"0\" file=\"a.vts\"/>\n"
            "    <DataSet timestep=\"12.5\" group=\"\" part=\"0\" file=\"c.vts\"/>\n"
            "    <DataSet timestep=\"20\" group=\"\" part=\"0\" file=\"b.vts\"/>\n"
            "  </Collection>\n"
            "</VTKFile>\n");
}

TEST(Pvd, DamagedCollectionIsReportedNamingIt) {
  const ScratchDirectory dir;
  const std::string path = dir.file("solution.pvd");
  write_pvd(path, {{1.0, "a.vts"}, {2.0, "b.vts"}});
  overwrite_bytes(path, 109, 1, 'x');  // the first DataSet line's "<"
  expect_runtime_error_naming([&] { read_pvd(path); }, path, "line 4");
  {
    std::ofstream os(path);
    os << "<?xml version=\"1.0\"?>\n";
  }
  expect_runtime_error_naming([&] { read_pvd(path); }, path, "not a ParaView collection");
  EXPECT_THROW(write_pvd(path, {{1.0, "a<b.vts"}}), std::invalid_argument);
}

}  // namespace
}  // namespace rollsim::io
