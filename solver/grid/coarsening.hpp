// SPDX-License-Identifier: MIT
// Multigrid coarsening of a C-O block: a coarse level keeps about every other node line in each
// direction. Node lines that carry topology (the apex line, the trailing edge, the symmetry
// planes, the tips, the wake-cut ends, the boundaries) are always kept, so a coarse level is
// again a C-O block described by a CoGridTopology. Between two kept lines a stretch of L fine
// cells becomes cells of two fine cells; an odd L puts one cell of one (or three) fine cells in
// the middle, so that every stretch is a palindrome: the y-mirror and the reflection about each
// tip (the wake-cut partner map) then hold on every level, and 71 streamwise cells coarsen too.
#pragma once

#include <vector>

#include "core/array3.hpp"
#include "core/vec3.hpp"
#include "grid/topology.hpp"

namespace rollsim::grid {

// One direction: coarse node c is fine node `nodes[c]`, so coarse cell c covers fine cells
// nodes[c] .. nodes[c + 1] - 1.
struct IndexCoarsening {
  std::vector<int> nodes;

  int coarse_cells() const { return static_cast<int>(nodes.size()) - 1; }
};

struct Coarsening {
  IndexCoarsening i, j, k;
};

// The kept fine nodes of one direction with `fine_nodes` nodes and these kept lines (which must
// include 0 and fine_nodes - 1).
IndexCoarsening coarsen_direction(int fine_nodes, std::vector<int> kept);

// The coarsening of a block of this topology, and whether it at least halves the cells.
Coarsening plan_coarsening(const CoGridTopology& fine);
bool coarsens(const CoGridTopology& fine, const Coarsening& plan);

CoGridTopology coarse_topology(const CoGridTopology& fine, const Coarsening& plan);
Array3<Vec3> coarse_nodes(const Array3<Vec3>& fine, const Coarsening& plan);

// Linear interpolation weights in index space from the coarse cell centres to each fine cell of
// one direction: value(f) = (1 - w[f]) coarse(lo[f]) + w[f] coarse(hi[f]). Beyond the first or
// last coarse centre the value is held, except in a periodic direction, where it wraps.
struct Prolongation1d {
  std::vector<int> lo;
  std::vector<int> hi;
  std::vector<double> w;
};
Prolongation1d prolongation_weights(const IndexCoarsening& c, bool periodic);

}  // namespace rollsim::grid
