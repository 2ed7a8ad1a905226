// SPDX-License-Identifier: MIT
#include "grid/coarsening.hpp"

#include <algorithm>
#include <stdexcept>

namespace rollsim::grid {
namespace {

// Coarse cell sizes of a stretch of `length` fine cells, a palindrome: twos, with a one (or a
// three) in the middle when the length is odd.
std::vector<int> stretch_sizes(int length) {
  if (length % 2 == 0) return std::vector<int>(length / 2, 2);
  const int twos = (length - 1) / 2;
  std::vector<int> sizes;
  const int middle = twos % 2 == 0 ? 1 : 3;
  const int half = twos % 2 == 0 ? twos / 2 : (twos - 1) / 2;
  sizes.assign(half, 2);
  sizes.push_back(middle);
  sizes.insert(sizes.end(), half, 2);
  return sizes;
}

}  // namespace

IndexCoarsening coarsen_direction(int fine_nodes, std::vector<int> kept) {
  std::sort(kept.begin(), kept.end());
  kept.erase(std::unique(kept.begin(), kept.end()), kept.end());
  if (kept.empty() || kept.front() != 0 || kept.back() != fine_nodes - 1) {
    throw std::invalid_argument("coarsen_direction: the kept lines must include both ends");
  }
  IndexCoarsening c;
  c.nodes.push_back(0);
  for (std::size_t s = 0; s + 1 < kept.size(); ++s) {
    int node = kept[s];
    for (int size : stretch_sizes(kept[s + 1] - kept[s])) {
      node += size;
      c.nodes.push_back(node);
    }
  }
  return c;
}

Coarsening plan_coarsening(const CoGridTopology& t) {
  const int q = t.quadrant;
  std::vector<int> kept_j = {0, q, 2 * q, 3 * q, 4 * q};
  for (int tip : {q, 3 * q}) {
    kept_j.push_back(tip - t.cut_cells);
    kept_j.push_back(tip + t.cut_cells);
  }
  return {coarsen_direction(t.ni, {0, t.i_trailing_edge, t.ni - 1}),
          coarsen_direction(t.nj, kept_j),
          coarsen_direction(t.nk, {0, t.nk - 1})};
}

bool coarsens(const CoGridTopology& t, const Coarsening& plan) {
  const long fine = static_cast<long>(t.ni - 1) * (t.nj - 1) * (t.nk - 1);
  const long coarse =
      static_cast<long>(plan.i.coarse_cells()) * plan.j.coarse_cells() * plan.k.coarse_cells();
  return 2 * coarse <= fine;
}

CoGridTopology coarse_topology(const CoGridTopology& t, const Coarsening& plan) {
  const auto coarse_index = [](const IndexCoarsening& c, int fine_node) {
    const auto it = std::find(c.nodes.begin(), c.nodes.end(), fine_node);
    if (it == c.nodes.end()) throw std::logic_error("coarse_topology: a kept line was dropped");
    return static_cast<int>(it - c.nodes.begin());
  };
  CoGridTopology c;
  c.ni = static_cast<int>(plan.i.nodes.size());
  c.nj = static_cast<int>(plan.j.nodes.size());
  c.nk = static_cast<int>(plan.k.nodes.size());
  c.i_trailing_edge = coarse_index(plan.i, t.i_trailing_edge);
  c.quadrant = coarse_index(plan.j, t.quadrant);
  c.cut_cells = c.quadrant - coarse_index(plan.j, t.quadrant - t.cut_cells);
  if (4 * c.quadrant != c.nj - 1 || coarse_index(plan.j, 3 * t.quadrant) != 3 * c.quadrant) {
    throw std::logic_error("coarse_topology: the coarse O lost its four equal quadrants");
  }
  return c;
}

Array3<Vec3> coarse_nodes(const Array3<Vec3>& fine, const Coarsening& plan) {
  const int ni = static_cast<int>(plan.i.nodes.size());
  const int nj = static_cast<int>(plan.j.nodes.size());
  const int nk = static_cast<int>(plan.k.nodes.size());
  Array3<Vec3> coarse(ni, nj, nk, Vec3::Zero());
  for (int k = 0; k < nk; ++k) {
    for (int j = 0; j < nj; ++j) {
      for (int i = 0; i < ni; ++i) {
        coarse(i, j, k) = fine(plan.i.nodes[i], plan.j.nodes[j], plan.k.nodes[k]);
      }
    }
  }
  return coarse;
}

Prolongation1d prolongation_weights(const IndexCoarsening& c, bool periodic) {
  const int n_coarse = c.coarse_cells();
  const int n_fine = c.nodes.back();
  std::vector<double> centre(n_coarse);
  for (int cc = 0; cc < n_coarse; ++cc) centre[cc] = 0.5 * (c.nodes[cc] + c.nodes[cc + 1]);
  Prolongation1d p;
  p.lo.resize(n_fine);
  p.hi.resize(n_fine);
  p.w.resize(n_fine);
  int lo = 0;
  for (int f = 0; f < n_fine; ++f) {
    const double x = f + 0.5;
    while (lo + 1 < n_coarse && centre[lo + 1] <= x) ++lo;
    if (x < centre[0] || (lo == n_coarse - 1 && x > centre[lo])) {
      // Before the first or after the last coarse centre.
      if (!periodic) {
        const int end = x < centre[0] ? 0 : n_coarse - 1;
        p.lo[f] = p.hi[f] = end;
        p.w[f] = 0.0;
        continue;
      }
      const double last = centre[n_coarse - 1] - n_fine;  // the last centre, wrapped before 0
      const double xw = x < centre[0] ? x : x - n_fine;
      p.lo[f] = n_coarse - 1;
      p.hi[f] = 0;
      p.w[f] = (xw - last) / (centre[0] - last);
      continue;
    }
    p.lo[f] = lo;
    p.hi[f] = lo + 1 < n_coarse ? lo + 1 : lo;
    p.w[f] = p.hi[f] == lo ? 0.0 : (x - centre[lo]) / (centre[lo + 1] - centre[lo]);
  }
  return p;
}

}  // namespace rollsim::grid
