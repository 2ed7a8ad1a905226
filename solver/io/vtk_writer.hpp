// SPDX-License-Identifier: MIT
// Structured-grid files that ParaView opens directly: legacy binary VTK (.vtk) and VTK XML
// (.vts).
#pragma once

#include <string>
#include <variant>
#include <vector>

#include "core/array3.hpp"
#include "core/vec3.hpp"
#include "grid/topology.hpp"

namespace rollsim::io {

// The whole block, with the cell volumes as cell data.
void write_vtk_volume(const std::string& path,
                      const Array3<Vec3>& nodes,
                      const Array3<double>& cell_volume);

// The k = 0 surface (wing, sting and wake cut) as an ni x nj x 1 grid, with the point field
// `body` = 1 on wing and sting and 0 inside the wake cut; with surface_cp ((ni - 1) x (nj - 1)
// x 1 face values), also the cell field `Cp`.
void write_vtk_surface(const std::string& path,
                       const Array3<Vec3>& nodes,
                       const grid::CoGridTopology& topology,
                       const Array3<double>* surface_cp = nullptr);

// A named cell array of a .vts file: one scalar or one 3-vector per cell, i fastest. It points
// to the array, which must outlive the write.
struct VtsCellArray {
  std::string name;
  std::variant<const Array3<double>*, const Array3<Vec3>*> values;
};

// A VTK XML StructuredGrid file: the nodes as points and the arrays as cell data, all Float64 in
// one raw appended block (header_type UInt64, little-endian). Throws std::invalid_argument if an
// array is not (ni - 1) x (nj - 1) x (nk - 1) cells, or its name is empty, repeated or not plain
// XML text.
void write_vts(const std::string& path,
               const Array3<Vec3>& nodes,
               const std::vector<VtsCellArray>& cells);

}  // namespace rollsim::io
