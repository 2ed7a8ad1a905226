// SPDX-License-Identifier: MIT
#include "grid/grid_spec.hpp"

#include <cmath>
#include <stdexcept>

namespace rollsim::grid {
namespace {

struct Preset {
  const char* name;
  int ni, nj, nk, ni_wing;
  double wall_spacing;
};

// Each preset halves (about) the cells of the one before it in every direction; the first wall
// spacing grows in proportion so that the normal stretching stays the same.
constexpr Preset kPresets[] = {
    {"fine", 143, 257, 65, 97, 0.002},
    {"paper", 72, 129, 33, 49, 0.004},
    {"medium", 37, 65, 17, 25, 0.008},
    {"coarse", 19, 33, 9, 13, 0.016},
    {"tiny", 10, 17, 7, 7, 0.03},
};

[[noreturn]] void fail(const std::string& field, const std::string& problem) {
  throw std::invalid_argument("grid." + field + ": " + problem);
}

}  // namespace

GridSpec grid_preset(std::string_view name) {
  for (const Preset& p : kPresets) {
    if (name == p.name) {
      GridSpec spec;
      spec.ni = p.ni;
      spec.nj = p.nj;
      spec.nk = p.nk;
      spec.ni_wing = p.ni_wing;
      spec.wall_spacing = p.wall_spacing;
      return spec;
    }
  }
  std::string known;
  for (const Preset& p : kPresets) {
    if (!known.empty()) known.append(", ");
    known.append(p.name);
  }
  fail("preset", "'" + std::string(name) + "' is not one of " + known);
}

std::vector<std::string> grid_preset_names() {
  std::vector<std::string> names;
  for (const Preset& p : kPresets) names.emplace_back(p.name);
  return names;
}

void set_dims(GridSpec& spec, int ni, int nj, int nk) {
  spec.ni = ni;
  spec.nj = nj;
  spec.nk = nk;
  spec.ni_wing = 1 + static_cast<int>(std::lround((ni - 1) * 48.0 / 71.0));
}

void validate(const GridSpec& s) {
  if (s.ni < 4) fail("ni", std::to_string(s.ni) + " is below 4");
  if (s.nk < 3) fail("nk", std::to_string(s.nk) + " is below 3");
  if (s.nj < 9 || (s.nj - 1) % 4 != 0) {
    fail("nj",
         std::to_string(s.nj) +
             " is not 4 q + 1 with q >= 2: the O has four equal quadrants between the "
             "lower and upper symmetry plane and the two leading-edge tips");
  }
  if (s.ni_wing < 3 || s.ni_wing > s.ni - 1) {
    fail("ni_wing",
         std::to_string(s.ni_wing) + " is not between 3 and ni - 1 = " + std::to_string(s.ni - 1));
  }
  if (!(s.farfield_upstream >= 2.0)) fail("farfield_upstream", "is below 2 root chords");
  if (!(s.wake_length >= 1.0)) fail("wake_length", "is below 1 root chord");
  if (!(s.wall_spacing > 0.0 && s.wall_spacing < 0.1)) {
    fail("wall_spacing", "is not in (0, 0.1) root chords");
  }
  if (!(s.apex_spacing > 0.01 && s.apex_spacing <= 2.0)) {
    fail("apex_spacing", "is not in (0.01, 2] (relative to uniform)");
  }
  if (!(s.trailing_edge_spacing > 0.01 && s.trailing_edge_spacing <= 2.0)) {
    fail("trailing_edge_spacing", "is not in (0.01, 2] (relative to uniform)");
  }
  if (!(s.junction_blend_start >= 0.64 && s.junction_blend_start < 1.0)) {
    fail("junction_blend_start",
         "is not in [0.64, 1): the sting emerges from the wing at x = 0.634 and the blend needs "
         "the junction");
  }
  if (!(s.junction_blend_end > s.junction_blend_start && s.junction_blend_end <= 1.0)) {
    fail("junction_blend_end", "is not in (junction_blend_start, 1]");
  }
}

}  // namespace rollsim::grid
