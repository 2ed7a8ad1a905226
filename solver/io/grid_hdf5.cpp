// SPDX-License-Identifier: MIT
#include "io/grid_hdf5.hpp"

#include <stdexcept>
#include <vector>

#include "grid/metrics.hpp"
#include "io/hdf5_file.hpp"

namespace rollsim::io {
namespace {

const char* const kGrid = "/grid";
const char* const kSpec = "/grid/spec";
const char* const kElevon = "/grid/elevon";

// The settings stored as attributes, one table per struct so writer and reader cannot drift.
struct IntField {
  const char* name;
  int grid::GridSpec::*member;
};
struct RealField {
  const char* name;
  double grid::GridSpec::*member;
};
struct ElevonField {
  const char* name;
  double grid::ElevonSpec::*member;
};

constexpr IntField kIntFields[] = {{"ni", &grid::GridSpec::ni},
                                   {"nj", &grid::GridSpec::nj},
                                   {"nk", &grid::GridSpec::nk},
                                   {"ni_wing", &grid::GridSpec::ni_wing}};
constexpr RealField kRealFields[] = {
    {"farfield_upstream", &grid::GridSpec::farfield_upstream},
    {"wake_length", &grid::GridSpec::wake_length},
    {"wall_spacing", &grid::GridSpec::wall_spacing},
    {"apex_spacing", &grid::GridSpec::apex_spacing},
    {"trailing_edge_spacing", &grid::GridSpec::trailing_edge_spacing},
    {"junction_blend_start", &grid::GridSpec::junction_blend_start},
    {"junction_blend_end", &grid::GridSpec::junction_blend_end}};
constexpr ElevonField kElevonFields[] = {{"hinge_x", &grid::ElevonSpec::hinge_x},
                                         {"transition_start", &grid::ElevonSpec::transition_start},
                                         {"transition_width", &grid::ElevonSpec::transition_width},
                                         {"volume_decay", &grid::ElevonSpec::volume_decay},
                                         {"wake_decay", &grid::ElevonSpec::wake_decay}};

std::vector<hsize_t> shape_kji(int ni, int nj, int nk) {
  return {static_cast<hsize_t>(nk), static_cast<hsize_t>(nj), static_cast<hsize_t>(ni)};
}

void write_topology(Hdf5File& f, const grid::CoGridTopology& t) {
  f.write_attribute(kGrid, "dims", std::vector<long>{t.ni, t.nj, t.nk});
  f.write_attribute(kGrid, "i_trailing_edge", static_cast<long>(t.i_trailing_edge));
  f.write_attribute(kGrid, "quadrant", static_cast<long>(t.quadrant));
  f.write_attribute(kGrid, "cut_cells", static_cast<long>(t.cut_cells));
  f.write_attribute(kGrid, "j_lower_symmetry", static_cast<long>(t.j_lower_symmetry()));
  f.write_attribute(kGrid, "j_port_tip", static_cast<long>(t.j_port_tip()));
  f.write_attribute(kGrid, "j_upper_symmetry", static_cast<long>(t.j_upper_symmetry()));
  f.write_attribute(kGrid, "j_starboard_tip", static_cast<long>(t.j_starboard_tip()));
}

}  // namespace

void write_node_datasets(Hdf5File& f, const Array3<Vec3>& x) {
  std::vector<double> component(x.size());
  for (int c = 0; c < 3; ++c) {
    for (std::size_t n = 0; n < x.size(); ++n) component[n] = x.data()[n][c];
    f.write_dataset(kNodeDatasets[c], shape_kji(x.ni(), x.nj(), x.nk()), component.data());
  }
}

Array3<Vec3> read_node_datasets(const Hdf5File& f, int ni, int nj, int nk) {
  Array3<Vec3> x(ni, nj, nk, Vec3::Zero());
  for (int c = 0; c < 3; ++c) {
    std::vector<hsize_t> shape;
    const std::vector<double> values = f.read_dataset(kNodeDatasets[c], shape);
    if (shape != shape_kji(ni, nj, nk)) {
      throw std::runtime_error(f.path() + ": " + kNodeDatasets[c] + " has the wrong shape");
    }
    for (std::size_t n = 0; n < values.size(); ++n) x.data()[n][c] = values[n];
  }
  return x;
}

void write_grid_hdf5(const std::string& path, const GridFile& file) {
  const grid::CoGrid& g = file.grid;
  const Array3<Vec3>& x = g.nodes;
  const grid::Metrics metrics = grid::compute_metrics(x);
  write_hdf5_atomically(path, kGridLayoutVersion, "rollsim C-O grid", [&](Hdf5File& f) {
    f.create_group(kGrid);
    f.create_group(kSpec);
    f.create_group(kElevon);
    f.write_attribute(kGrid, "delta_deg", file.delta_deg);
    f.write_attribute(kGrid, "index_order", std::string("datasets are [k][j][i], i fastest"));
    write_topology(f, g.topology);
    for (const IntField& field : kIntFields) {
      f.write_attribute(kSpec, field.name, static_cast<long>(g.spec.*field.member));
    }
    for (const RealField& field : kRealFields)
      f.write_attribute(kSpec, field.name, g.spec.*field.member);
    for (const ElevonField& field : kElevonFields) {
      f.write_attribute(kElevon, field.name, file.elevon.*field.member);
    }

    write_node_datasets(f, x);
    f.write_dataset("/grid/station_x", {g.station_x.size()}, g.station_x.data());
    f.write_dataset("/grid/level_tau", {g.level_tau.size()}, g.level_tau.data());
    const Array3<double>& v = metrics.volume;
    f.write_dataset("/grid/cell_volume", shape_kji(v.ni(), v.nj(), v.nk()), v.data());
  });
}

GridFile read_grid_hdf5(const std::string& path) {
  const Hdf5File f = Hdf5File::open_read_only(path);
  f.require_layout_version("grid", kGridLayoutVersion);
  GridFile file;
  grid::CoGrid& g = file.grid;
  for (const IntField& field : kIntFields) {
    g.spec.*field.member = static_cast<int>(f.read_long_attribute(kSpec, field.name));
  }
  for (const RealField& field : kRealFields)
    g.spec.*field.member = f.read_double_attribute(kSpec, field.name);
  for (const ElevonField& field : kElevonFields) {
    file.elevon.*field.member = f.read_double_attribute(kElevon, field.name);
  }
  file.delta_deg = f.read_double_attribute(kGrid, "delta_deg");
  try {
    g.topology = grid::c_o_topology(g.spec);
    grid::validate(file.elevon);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(path + ": stored settings are invalid: " + e.what());
  }
  const grid::CoGridTopology& t = g.topology;
  if (f.read_long_array_attribute(kGrid, "dims") != std::vector<long>{t.ni, t.nj, t.nk} ||
      f.read_long_attribute(kGrid, "cut_cells") != t.cut_cells ||
      f.read_long_attribute(kGrid, "i_trailing_edge") != t.i_trailing_edge ||
      f.read_long_attribute(kGrid, "quadrant") != t.quadrant ||
      f.read_long_attribute(kGrid, "j_starboard_tip") != t.j_starboard_tip()) {
    throw std::runtime_error(path + ": /grid index attributes disagree with /grid/spec");
  }

  g.nodes = read_node_datasets(f, t.ni, t.nj, t.nk);
  std::vector<hsize_t> shape;
  g.station_x = f.read_dataset("/grid/station_x", shape);
  if (g.station_x.size() != static_cast<std::size_t>(t.ni)) {
    throw std::runtime_error(path + ": /grid/station_x does not have ni values");
  }
  g.level_tau = f.read_dataset("/grid/level_tau", shape);
  if (g.level_tau.size() != static_cast<std::size_t>(t.nk)) {
    throw std::runtime_error(path + ": /grid/level_tau does not have nk values");
  }
  // Derived data, but read so that a corrupt copy is reported rather than left in the file.
  f.read_dataset("/grid/cell_volume", shape);
  if (shape != shape_kji(t.ni - 1, t.nj - 1, t.nk - 1)) {
    throw std::runtime_error(path + ": /grid/cell_volume has the wrong shape");
  }
  return file;
}

}  // namespace rollsim::io
