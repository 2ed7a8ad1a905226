// SPDX-License-Identifier: MIT
// The grid file (HDF5, layout in grid/README.md): node coordinates, the generator's settings,
// the index conventions and the cell volumes, readable with h5py or h5dump alone.
#pragma once

#include <string>

#include "grid/c_o_grid.hpp"
#include "grid/deformation.hpp"
#include "io/hdf5_file.hpp"

namespace rollsim::io {

inline constexpr long kGridLayoutVersion = 1;

struct GridFile {
  grid::CoGrid grid;  // nodes as stored (deflected by delta_deg if it is not zero)
  grid::ElevonSpec elevon;
  double delta_deg = 0.0;
};

// Written atomically (temporary file, fsync, rename).
void write_grid_hdf5(const std::string& path, const GridFile& file);

// Throws std::runtime_error naming the file and the missing or inconsistent item.
GridFile read_grid_hdf5(const std::string& path);

// The node coordinates as /grid/x, /grid/y, /grid/z ([k][j][i]), shared by every rollsim file
// that carries a grid; reading checks the shape (ni, nj, nk).
inline constexpr const char* kNodeDatasets[3] = {"/grid/x", "/grid/y", "/grid/z"};
void write_node_datasets(Hdf5File& file, const Array3<Vec3>& nodes);
Array3<Vec3> read_node_datasets(const Hdf5File& file, int ni, int nj, int nk);

}  // namespace rollsim::io
