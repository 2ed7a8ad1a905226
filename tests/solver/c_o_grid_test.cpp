// SPDX-License-Identifier: MIT
#include "grid/c_o_grid.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

#include "grid/body.hpp"
#include "grid/metrics.hpp"
#include "grid/quality.hpp"

namespace rollsim::grid {
namespace {

// Generated once per preset: the paper grid is reused by several tests.
const CoGrid& preset_grid(const std::string& name) {
  static std::map<std::string, CoGrid> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, generate_c_o_grid(grid_preset(name))).first;
  return it->second;
}

class EveryPreset : public ::testing::TestWithParam<std::string> {};

INSTANTIATE_TEST_SUITE_P(Presets,
                         EveryPreset,
                         ::testing::Values("tiny", "coarse", "medium", "paper"));

TEST_P(EveryPreset, BodyNodesLieOnTheAnalyticSurface) {
  const CoGrid& g = preset_grid(GetParam());
  const CoGridTopology& t = g.topology;
  for (int i = 0; i < t.ni; ++i) {
    for (int j = 0; j < t.nj; ++j) {
      const Vec3& p = g.nodes(i, j, 0);
      EXPECT_EQ(p.x(), g.station_x[i]);
      EXPECT_NEAR(std::abs(p.z()), body_half_height(p.x(), p.y()), 1e-14)
          << "node " << i << "," << j << " at x=" << p.x() << " y=" << p.y();
      if (p.x() <= 1.0) {
        EXPECT_LE(std::abs(p.y()), wing_half_span(p.x()) * (1 + 1e-15));
      }
    }
    // The sharp leading edges (and behind the wing, the ends of the wake cut) are nodes.
    const double span = i <= t.i_trailing_edge ? wing_half_span(g.station_x[i]) : kWingHalfSpan;
    EXPECT_DOUBLE_EQ(g.nodes(i, t.j_starboard_tip(), 0).y(), span);
    EXPECT_DOUBLE_EQ(g.nodes(i, t.j_port_tip(), 0).y(), -span);
    EXPECT_EQ(g.nodes(i, t.j_starboard_tip(), 0).z(), 0.0);
  }
}

TEST_P(EveryPreset, WingStationsRunFromApexToTrailingEdgeAndTheWakeToTheOutflow) {
  const CoGrid& g = preset_grid(GetParam());
  EXPECT_EQ(g.station_x.front(), 0.0);
  EXPECT_EQ(g.station_x[g.topology.i_trailing_edge], 1.0);
  EXPECT_NEAR(g.station_x.back(), 1.0 + g.spec.wake_length, 1e-12);
  for (std::size_t i = 1; i < g.station_x.size(); ++i)
    EXPECT_LT(g.station_x[i - 1], g.station_x[i]);
}

TEST_P(EveryPreset, PlanformAreaOfTheUpperAndLowerSurfaceIsTheDeltaWing) {
  // The k = 0 face vectors over the wing point out of the body; their z components are the
  // projected areas, which tile the triangular planform exactly.
  const CoGrid& g = preset_grid(GetParam());
  const CoGridTopology& t = g.topology;
  const Metrics m = compute_metrics(g.nodes);
  double upper = 0.0;
  double lower = 0.0;
  for (int i = 0; i < t.i_trailing_edge; ++i) {
    for (int j = 0; j < t.nj - 1; ++j) {
      const double sz = m.face_k(i, j, 0).z();
      if (j >= t.j_port_tip() && j < t.j_starboard_tip()) {
        upper += sz;
      } else {
        lower -= sz;
      }
    }
  }
  EXPECT_NEAR(upper, kWingHalfSpan, 1e-13);
  EXPECT_NEAR(lower, kWingHalfSpan, 1e-13);
}

TEST_P(EveryPreset, StingNodesBehindTheWingLieOnItsCircle) {
  const CoGrid& g = preset_grid(GetParam());
  const CoGridTopology& t = g.topology;
  const int j_junction = t.j_starboard_tip() - t.cut_cells;
  for (int i = t.i_trailing_edge; i < t.ni; ++i) {
    const double r = sting_radius(g.station_x[i]);
    EXPECT_DOUBLE_EQ(g.nodes(i, t.j_upper_symmetry(), 0).z(), r);
    EXPECT_DOUBLE_EQ(g.nodes(i, t.j_lower_symmetry(), 0).z(), -r);
    for (int j = t.j_upper_symmetry(); j <= j_junction; ++j) {
      const Vec3& p = g.nodes(i, j, 0);
      EXPECT_NEAR(std::hypot(p.y(), p.z()), r, 1e-15) << "node " << i << "," << j;
    }
    EXPECT_EQ(g.nodes(i, j_junction, 0).y(), r);  // the wake cut starts at the junction
    EXPECT_EQ(g.nodes(i, j_junction, 0).z(), 0.0);
  }
}

TEST_P(EveryPreset, OClosesExactlyAndTheGridIsMirrorSymmetric) {
  const CoGrid& g = preset_grid(GetParam());
  const CoGridTopology& t = g.topology;
  for (int k = 0; k < t.nk; ++k) {
    for (int i = 0; i < t.ni; ++i) {
      EXPECT_EQ(g.nodes(i, 0, k), g.nodes(i, t.nj - 1, k));
      for (int j = 0; j < t.nj; ++j) {
        const Vec3& p = g.nodes(i, j, k);
        const Vec3& m = g.nodes(i, t.mirror_node_j(j), k);
        ASSERT_EQ(m, Vec3(p.x(), -p.y(), p.z())) << "node " << i << "," << j << "," << k;
      }
    }
  }
}

TEST_P(EveryPreset, WakeCutFacesCoincideWithTheirPartners) {
  const CoGrid& g = preset_grid(GetParam());
  const CoGridTopology& t = g.topology;
  const Metrics m = compute_metrics(g.nodes);
  int cut_faces = 0;
  for (int ic = 0; ic < t.ni - 1; ++ic) {
    for (int jc = 0; jc < t.nj - 1; ++jc) {
      if (!t.is_cut_face(ic, jc)) continue;
      ++cut_faces;
      const int pc = t.cut_partner_cell_j(jc);
      ASSERT_TRUE(t.is_cut_face(ic, pc));
      EXPECT_EQ(t.cut_partner_cell_j(pc), jc);
      // The face of cell jc spans nodes jc, jc + 1; its partner's spans pc + 1, pc.
      for (int di = 0; di < 2; ++di) {
        EXPECT_EQ(g.nodes(ic + di, jc, 0), g.nodes(ic + di, pc + 1, 0));
        EXPECT_EQ(g.nodes(ic + di, jc + 1, 0), g.nodes(ic + di, pc, 0));
      }
      EXPECT_EQ(m.face_k(ic, jc, 0), -m.face_k(ic, pc, 0));
    }
  }
  EXPECT_EQ(cut_faces, 4 * t.cut_cells * (t.ni - 1 - t.i_trailing_edge));
  // The first sting face next to each junction is a wall: its partner does not coincide.
  const int i_wake = t.i_trailing_edge + 1;
  const int jc_sting = t.j_starboard_tip() - t.cut_cells - 1;
  EXPECT_FALSE(t.is_cut_face(i_wake, jc_sting));
  EXPECT_NE(g.nodes(i_wake, jc_sting, 0), g.nodes(i_wake, 2 * t.j_starboard_tip() - jc_sting, 0));
}

TEST_P(EveryPreset, ApexLineIsSingularAndCarriesNoArea) {
  const CoGrid& g = preset_grid(GetParam());
  const CoGridTopology& t = g.topology;
  for (int k = 0; k < t.nk; ++k) {
    const Vec3 p = g.nodes(0, 0, k);
    EXPECT_EQ(p.y(), 0.0);
    EXPECT_EQ(p.z(), 0.0);
    EXPECT_DOUBLE_EQ(p.x(), -0.5 * g.level_tau[k] * g.level_tau[k]);
    if (k > 0) {
      EXPECT_LT(p.x(), g.nodes(0, 0, k - 1).x());
    }
    for (int j = 0; j < t.nj; ++j) ASSERT_EQ(g.nodes(0, j, k), p);
  }
  EXPECT_NEAR(g.nodes(0, 0, t.nk - 1).x(), -g.spec.farfield_upstream, 1e-12);
}

TEST_P(EveryPreset, AllCellsArePositiveAndTheFarFieldIsFar) {
  const CoGrid& g = preset_grid(GetParam());
  const Metrics m = compute_metrics(g.nodes);
  const GridQuality q = assess_quality(g.nodes, m, g.topology);
  EXPECT_EQ(q.nonpositive_volumes, 0);
  EXPECT_GT(q.volume_min, 0.0);
  EXPECT_LT(q.skewness_max, 0.8);
  EXPECT_EQ(q.degenerate_faces, static_cast<long>(g.spec.nj - 1) * (g.spec.nk - 1));
  EXPECT_GE(q.farfield_distance, g.spec.farfield_upstream - 1e-9);
  EXPECT_GE(q.outflow_distance, g.spec.wake_length - 0.01);
}

TEST(CoGrid, PaperPresetIsTheStudysGrid) {
  const CoGrid& g = preset_grid("paper");
  EXPECT_EQ(g.nodes.ni(), 72);
  EXPECT_EQ(g.nodes.nj(), 129);
  EXPECT_EQ(g.nodes.nk(), 33);
  EXPECT_EQ(g.topology.i_trailing_edge + 1, 49);  // points from apex to trailing edge
  EXPECT_EQ(g.topology.j_starboard_tip(), 96);
  EXPECT_EQ(g.topology.j_upper_symmetry(), 64);
}

TEST(CoGrid, FinePresetHasTwiceThePaperCellsEachWayAndOnlyPositiveVolumes) {
  const GridSpec paper = grid_preset("paper");
  const GridSpec fine = grid_preset("fine");
  EXPECT_EQ(fine.ni, 143);
  EXPECT_EQ(fine.nj, 257);
  EXPECT_EQ(fine.nk, 65);
  EXPECT_EQ(fine.ni_wing, 97);
  EXPECT_EQ(fine.ni - 1, 2 * (paper.ni - 1));
  EXPECT_EQ(fine.nj - 1, 2 * (paper.nj - 1));
  EXPECT_EQ(fine.nk - 1, 2 * (paper.nk - 1));
  EXPECT_EQ(fine.ni_wing - 1, 2 * (paper.ni_wing - 1));
  EXPECT_EQ(fine.wall_spacing, 0.5 * paper.wall_spacing);
  // Not one of EveryPreset: its 2.3 M cells take about a second to generate and measure once.
  const CoGrid g = generate_c_o_grid(fine);
  EXPECT_EQ(g.topology.i_trailing_edge + 1, 97);
  const Array3<double> volume = compute_metrics(g.nodes).volume;
  EXPECT_EQ(volume.size(), 2326528u);
  EXPECT_EQ(std::count_if(volume.begin(), volume.end(), [](double v) { return !(v > 0.0); }), 0);
}

TEST(CoGrid, ClusteredAtTheWallTheLeadingEdgeAndTheTrailingEdge) {
  const CoGrid& g = preset_grid("paper");
  const CoGridTopology& t = g.topology;
  const int i_te = t.i_trailing_edge;
  // First cell height at the trailing-edge midspan, on the plate between sting and tip.
  const int j_mid = t.j_starboard_tip() - t.cut_cells / 2;
  const double h_wall = (g.nodes(i_te, j_mid, 1) - g.nodes(i_te, j_mid, 0)).norm();
  EXPECT_NEAR(h_wall, g.spec.wall_spacing, 0.3 * g.spec.wall_spacing);
  const double h_outer = (g.nodes(i_te, j_mid, t.nk - 1) - g.nodes(i_te, j_mid, t.nk - 2)).norm();
  EXPECT_GT(h_outer, 50 * h_wall);
  // Spanwise spacing at the leading edge is much finer than at midspan.
  const int i_mid = i_te / 2;
  const int j_tip = t.j_starboard_tip();
  const double dy_tip = std::abs(g.nodes(i_mid, j_tip, 0).y() - g.nodes(i_mid, j_tip - 1, 0).y());
  const double dy_mid =
      std::abs(g.nodes(i_mid, j_tip - 16, 0).y() - g.nodes(i_mid, j_tip - 17, 0).y());
  EXPECT_LT(dy_tip, 0.1 * dy_mid);
  // Streamwise spacing at the trailing edge is finer than at mid-chord.
  const double dx_te = g.station_x[i_te] - g.station_x[i_te - 1];
  const double dx_mid = g.station_x[i_mid + 1] - g.station_x[i_mid];
  EXPECT_LT(dx_te, 0.7 * dx_mid);
}

TEST(CoGrid, AnyDimensionsWorkIncludingOddCellCountsAndFinerGrids) {
  for (auto [ni, nj, nk] : {std::tuple{12, 21, 8},
                            std::tuple{32, 25, 12},
                            std::tuple{50, 97, 24},
                            std::tuple{101, 161, 41}}) {
    GridSpec spec = grid_preset("paper");
    set_dims(spec, ni, nj, nk);
    const CoGrid g = generate_c_o_grid(spec);
    const GridQuality q = assess_quality(g.nodes, compute_metrics(g.nodes), g.topology);
    EXPECT_EQ(q.nonpositive_volumes, 0) << ni << "x" << nj << "x" << nk;
    EXPECT_EQ(g.nodes(0, 0, 0), g.nodes(0, nj - 1, 0));
  }
}

TEST(CoGrid, InvalidDimensionsAreRefusedNamingTheField) {
  GridSpec spec = grid_preset("tiny");
  spec.nj = 18;
  try {
    generate_c_o_grid(spec);
    FAIL() << "nj = 18 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("grid.nj"), std::string::npos) << e.what();
  }
  spec = grid_preset("tiny");
  spec.ni_wing = spec.ni;
  EXPECT_THROW(generate_c_o_grid(spec), std::invalid_argument);
  EXPECT_THROW(grid_preset("huge"), std::invalid_argument);
}

TEST(CoGrid, SameGridForOneAndTwoThreads) {
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const CoGrid one = generate_c_o_grid(grid_preset("medium"));
  omp_set_num_threads(2);
  const CoGrid two = generate_c_o_grid(grid_preset("medium"));
  omp_set_num_threads(threads);
  EXPECT_TRUE(one.nodes == two.nodes);
  const GridQuality q1 = assess_quality(one.nodes, compute_metrics(one.nodes), one.topology);
  const GridQuality q2 = assess_quality(two.nodes, compute_metrics(two.nodes), two.topology);
  EXPECT_EQ(q1.volume_sum, q2.volume_sum);
}

}  // namespace
}  // namespace rollsim::grid
