// SPDX-License-Identifier: MIT
// A structured block as the flow solver sees it: the C-O topology, the node coordinates, their
// finite-volume metrics and, for a moving grid, the grid speed through every face. Each
// multigrid level is one Block.
#pragma once

#include "core/array3.hpp"
#include "core/vec3.hpp"
#include "grid/metrics.hpp"
#include "grid/topology.hpp"

namespace rollsim::grid {

struct Block {
  CoGridTopology topology;
  Array3<Vec3> nodes;
  Metrics metrics;
  FaceScalars face_speed;  // x_t . S of every face; empty for a fixed grid

  // Cells in each direction.
  int ci() const { return nodes.ni() - 1; }
  int cj() const { return nodes.nj() - 1; }
  int ck() const { return nodes.nk() - 1; }

  double speed_i(int i, int j, int k) const {
    return face_speed.empty() ? 0.0 : face_speed.i(i, j, k);
  }
  double speed_j(int i, int j, int k) const {
    return face_speed.empty() ? 0.0 : face_speed.j(i, j, k);
  }
  double speed_k(int i, int j, int k) const {
    return face_speed.empty() ? 0.0 : face_speed.k(i, j, k);
  }

  // The centroid of cell (i, j, k) taken as the mean of its eight nodes.
  Vec3 cell_centre(int i, int j, int k) const;
  // The centre of face k = kn of cell column (i, j): the mean of its four nodes.
  Vec3 k_face_centre(int i, int j, int kn) const;
};

// A fixed block on these nodes, its metrics computed.
Block make_block(const CoGridTopology& topology, Array3<Vec3> nodes);

}  // namespace rollsim::grid
