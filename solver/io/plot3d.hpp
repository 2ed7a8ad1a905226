// SPDX-License-Identifier: MIT
// PLOT3D grid files: multi-block, whole (no iblank), 3-D, double precision, Fortran unformatted
// records (4-byte length markers), native little-endian byte order. In ParaView's PLOT3D reader:
// Binary, Multi Grid, Byte Count, Double Precision, no IBlanking, little endian.
#pragma once

#include <string>
#include <vector>

#include "core/array3.hpp"
#include "core/vec3.hpp"

namespace rollsim::io {

void write_plot3d(const std::string& path, const std::vector<const Array3<Vec3>*>& blocks);

// Throws std::runtime_error naming the file and the malformed record.
std::vector<Array3<Vec3>> read_plot3d(const std::string& path);

}  // namespace rollsim::io
