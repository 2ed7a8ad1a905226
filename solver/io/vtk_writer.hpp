// SPDX-License-Identifier: MIT
// Legacy binary VTK structured-grid files (ParaView opens them directly).
#pragma once

#include <string>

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

}  // namespace rollsim::io
