// SPDX-License-Identifier: MIT
// The settings of the C-O grid generator, with the named presets.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace rollsim::grid {

struct GridSpec {
  int ni = 72;   // streamwise points: apex singular line (i = 0) through the wake to the outflow
  int nj = 129;  // points around the closed O; nj - 1 must be a multiple of 4
  int nk = 33;   // points from the body surface to the far field
  int ni_wing = 49;  // streamwise points from the apex to the trailing edge, both included
  double farfield_upstream = 8.0;  // far field distance upstream of the apex [c_r]
  double wake_length = 8.0;        // outflow distance behind the trailing edge, on the axis [c_r]
  double wall_spacing = 0.004;     // first cell height at the trailing-edge midspan [c_r]
  double apex_spacing = 0.5;       // first streamwise spacing at the apex, relative to uniform
  double trailing_edge_spacing = 0.5;  // last streamwise spacing at the trailing edge, ditto
  // Between these stations the circumferential distribution is blended from uniform in the
  // elliptic angle into one with a node on the wing-sting junction (the sting emerges from the
  // wing at x = 0.634); from junction_blend_end on, and along the wake, the junction is a node.
  double junction_blend_start = 0.66;
  double junction_blend_end = 0.8;

  bool operator==(const GridSpec&) const = default;
};

// The presets: fine (143 x 257 x 65, twice the paper's cells in every direction, for grid
// convergence), paper (72 x 129 x 33, the study's grid), medium and coarse (each about half the
// points of the previous in every direction) and tiny (for fast solver unit tests).
GridSpec grid_preset(std::string_view name);
std::vector<std::string> grid_preset_names();

// Sets ni, nj, nk and derives ni_wing in the paper's proportion (48 of 71 cells on the wing).
void set_dims(GridSpec& spec, int ni, int nj, int nk);

// Throws std::invalid_argument naming the field and the problem.
void validate(const GridSpec& spec);

}  // namespace rollsim::grid
