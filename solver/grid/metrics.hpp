// SPDX-License-Identifier: MIT
// Finite-volume metrics of a structured block of hexahedra: face area vectors and cell volumes.
// Face vectors are half the cross product of the face diagonals, which closes every cell
// exactly (the six outward vectors sum to zero), and the volume is the divergence theorem
// applied to x over those faces, so volumes of neighbouring cells add up to the volume they
// enclose together. A collapsed face (the apex line) gets a zero vector: it carries no flux.
#pragma once

#include "core/array3.hpp"
#include "core/vec3.hpp"

namespace rollsim::grid {

// One scalar per face, in the layout of Metrics' face arrays.
struct FaceScalars {
  Array3<double> i;
  Array3<double> j;
  Array3<double> k;

  bool empty() const { return i.size() == 0; }
};

struct Metrics {
  Array3<Vec3> face_i;    // (ni, nj-1, nk-1): face at node plane i of cell column (j, k), +i
  Array3<Vec3> face_j;    // (ni-1, nj, nk-1): face at node plane j, pointing +j
  Array3<Vec3> face_k;    // (ni-1, nj-1, nk): face at node plane k, pointing +k
  Array3<double> volume;  // (ni-1, nj-1, nk-1)
};

Metrics compute_metrics(const Array3<Vec3>& nodes);

// Sum of the outward face vectors of cell (i, j, k); zero to round-off for a closed cell.
Vec3 closure_vector(const Metrics& m, int i, int j, int k);

// The volume each face sweeps as the nodes move from `from` to `to`: the trilinear hexahedron
// between its two positions (exactly the volume the cells' divergence formula gives it),
// positive when the face moves along its vector. The swept volumes of a cell's six faces (outward)
// add up to its change of volume to round-off, which is the geometric conservation law of the
// moving grid.
FaceScalars swept_volumes(const Array3<Vec3>& from, const Array3<Vec3>& to);

// Volume enclosed by the block's six boundary surfaces (divergence theorem on the boundary
// faces only), for comparison with the sum of the cell volumes.
double boundary_enclosed_volume(const Array3<Vec3>& nodes);

}  // namespace rollsim::grid
