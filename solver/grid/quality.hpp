// SPDX-License-Identifier: MIT
// Grid quality figures for the generator's summary and the tests.
#pragma once

#include "core/array3.hpp"
#include "core/vec3.hpp"
#include "grid/metrics.hpp"
#include "grid/topology.hpp"

namespace rollsim::grid {

struct GridQuality {
  long cells = 0;
  double volume_min = 0.0;
  double volume_max = 0.0;
  long nonpositive_volumes = 0;
  // Per cell, the three directions joining opposite face centres; skewness is the largest
  // |cos| of the angles between them (0 for an orthogonal cell, 1 for a flat one).
  double skewness_max = 0.0;
  // Per cell, the longest of those three lengths over the shortest.
  double aspect_ratio_max = 0.0;
  // Distance from each body node (k = 0, wing and sting, not the wake cut) to its k = 1 node.
  double wall_spacing_min = 0.0;
  double wall_spacing_max = 0.0;
  // Faces whose area is below 1e-12 of the largest face of their cell (the apex line).
  long degenerate_faces = 0;
  // Smallest distance from a body node to a node of the outer (k = nk - 1) boundary.
  double farfield_distance = 0.0;
  // Smallest distance from a wing node (i <= trailing edge) to a node of the outflow station.
  double outflow_distance = 0.0;
  // Largest |sum of outward face vectors| of a cell over the sum of its face areas.
  double closure_error_max = 0.0;
  double volume_sum = 0.0;
};

GridQuality assess_quality(const Array3<Vec3>& nodes,
                           const Metrics& metrics,
                           const CoGridTopology& topology);

}  // namespace rollsim::grid
