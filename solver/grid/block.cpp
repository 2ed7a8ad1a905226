// SPDX-License-Identifier: MIT
#include "grid/block.hpp"

#include <stdexcept>
#include <utility>

namespace rollsim::grid {

Vec3 Block::cell_centre(int i, int j, int k) const {
  Vec3 sum = Vec3::Zero();
  for (int dk = 0; dk < 2; ++dk) {
    for (int dj = 0; dj < 2; ++dj) {
      for (int di = 0; di < 2; ++di) sum += nodes(i + di, j + dj, k + dk);
    }
  }
  return 0.125 * sum;
}

Vec3 Block::k_face_centre(int i, int j, int kn) const {
  return 0.25 *
         (nodes(i, j, kn) + nodes(i + 1, j, kn) + nodes(i + 1, j + 1, kn) + nodes(i, j + 1, kn));
}

Block make_block(const CoGridTopology& topology, Array3<Vec3> nodes) {
  if (nodes.ni() != topology.ni || nodes.nj() != topology.nj || nodes.nk() != topology.nk) {
    throw std::invalid_argument("make_block: the nodes do not have the topology's dimensions");
  }
  Block block{topology, std::move(nodes), {}, {}};
  block.metrics = compute_metrics(block.nodes);
  return block;
}

}  // namespace rollsim::grid
