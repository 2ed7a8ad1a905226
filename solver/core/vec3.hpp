// SPDX-License-Identifier: MIT
// The one 3-vector type of the geometry code.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace rollsim {

using Vec3 = Eigen::Vector3d;

}  // namespace rollsim
