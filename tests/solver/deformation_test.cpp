// SPDX-License-Identifier: MIT
#include "grid/deformation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "grid/body.hpp"
#include "grid/c_o_grid.hpp"
#include "grid/metrics.hpp"
#include "grid/quality.hpp"
#include "grid/smooth_step.hpp"

namespace rollsim::grid {
namespace {

constexpr double kRad = std::numbers::pi / 180.0;

struct Deformed {
  CoGrid grid;
  ElevonDeformation deformation;
  explicit Deformed(const std::string& preset)
      : grid(generate_c_o_grid(grid_preset(preset))), deformation(grid, ElevonSpec{}) {}
  Array3<Vec3> at(double delta) const {
    Array3<Vec3> out;
    deformation.deform(delta, out);
    return out;
  }
};

const Deformed& paper() {
  static const Deformed d("paper");
  return d;
}

TEST(ElevonDeformation, EveryCellStaysPositiveUpToTenDegreesEitherWay) {
  const Deformed& d = paper();
  for (double delta = -10.0; delta <= 10.0; delta += 2.5) {
    const Array3<Vec3> x = d.at(delta);
    const GridQuality q = assess_quality(x, compute_metrics(x), d.grid.topology);
    EXPECT_EQ(q.nonpositive_volumes, 0) << "delta " << delta;
    EXPECT_LT(q.skewness_max, 0.95) << "delta " << delta;
  }
  for (const char* preset : {"tiny", "coarse", "medium"}) {
    const Deformed other(preset);
    for (double delta : {-10.0, 10.0}) {
      const Array3<Vec3> x = other.at(delta);
      EXPECT_EQ(assess_quality(x, compute_metrics(x), other.grid.topology).nonpositive_volumes, 0)
          << preset << " delta " << delta;
    }
  }
}

TEST(ElevonDeformation, NegativeDeflectionIsTheMirrorImage) {
  const Deformed& d = paper();
  const CoGridTopology& t = d.grid.topology;
  const Array3<Vec3> plus = d.at(7.5);
  const Array3<Vec3> minus = d.at(-7.5);
  for (int k = 0; k < t.nk; ++k) {
    for (int j = 0; j < t.nj; ++j) {
      for (int i = 0; i < t.ni; ++i) {
        const Vec3& p = plus(i, j, k);
        ASSERT_EQ(minus(i, t.mirror_node_j(j), k), Vec3(p.x(), -p.y(), p.z()))
            << "node " << i << "," << j << "," << k;
      }
    }
  }
}

TEST(ElevonDeformation, ElevonSurfaceRotatesAboutTheHingeLine) {
  // On the body, every node behind the hinge moves as the mean surface rotated by
  // delta * blend(|y|) about x = 0.9: starboard trailing edge down, port up.
  const Deformed& d = paper();
  const CoGridTopology& t = d.grid.topology;
  const ElevonSpec spec;
  const double delta = 10.0;
  const Array3<Vec3> x = d.at(delta);
  int full = 0;
  for (int i = 0; i <= t.i_trailing_edge; ++i) {
    for (int j = 0; j < t.nj; ++j) {
      const Vec3& p0 = d.grid.nodes(i, j, 0);
      const Vec3& p = x(i, j, 0);
      const double arm = std::max(0.0, p0.x() - spec.hinge_x);
      const double eta = std::abs(p0.y()) / kWingHalfSpan;
      const double blend = smooth_step((eta - spec.transition_start) / spec.transition_width);
      const double theta = (p0.y() > 0.0 ? 1.0 : -1.0) * blend * delta * kRad;
      EXPECT_NEAR(p.x() - p0.x(), arm * (std::cos(theta) - 1.0), 1e-15);
      EXPECT_EQ(p.y(), p0.y());
      EXPECT_NEAR(p.z() - p0.z(), -arm * std::sin(theta), 1e-15);
      if (i == t.i_trailing_edge && blend == 1.0) {
        ++full;
        EXPECT_NEAR(p.z(), (p0.y() > 0.0 ? -1.0 : 1.0) * 0.1 * std::sin(delta * kRad), 1e-15);
      }
    }
  }
  EXPECT_GT(full, 4 * t.quadrant / 2);  // most of the trailing edge is fully deflected
}

TEST(ElevonDeformation, WingAheadOfTheHingeAndTheStingDoNotMove) {
  const Deformed& d = paper();
  const CoGridTopology& t = d.grid.topology;
  const Array3<Vec3> x = d.at(-10.0);
  for (int i = 0; i < t.ni; ++i) {
    for (int j = 0; j < t.nj; ++j) {
      const Vec3& p0 = d.grid.nodes(i, j, 0);
      const bool sting = std::abs(p0.y()) <= sting_radius(p0.x()) && p0.x() > 0.9;
      if (p0.x() <= 0.9 || sting) {
        ASSERT_EQ(x(i, j, 0), p0) << "node " << i << "," << j;
      }
    }
  }
}

TEST(ElevonDeformation, WakeCutStaysClosed) {
  const Deformed& d = paper();
  const CoGridTopology& t = d.grid.topology;
  const Array3<Vec3> x = d.at(10.0);
  bool moved = false;
  for (int ic = t.i_trailing_edge; ic < t.ni - 1; ++ic) {
    for (int jc = 0; jc < t.nj - 1; ++jc) {
      if (!t.is_cut_face(ic, jc)) continue;
      const int pc = t.cut_partner_cell_j(jc);
      ASSERT_EQ(x(ic, jc, 0), x(ic, pc + 1, 0));
      ASSERT_EQ(x(ic, jc + 1, 0), x(ic, pc, 0));
      moved = moved || x(ic, jc, 0) != d.grid.nodes(ic, jc, 0);
    }
  }
  EXPECT_TRUE(moved) << "the cut should follow the deflected trailing edge";
}

TEST(ElevonDeformation, DisplacementDecaysAwayFromTheBody) {
  const Deformed& d = paper();
  const CoGridTopology& t = d.grid.topology;
  const ElevonSpec spec;
  const Array3<Vec3> x = d.at(10.0);
  double previous = std::numeric_limits<double>::infinity();
  for (int k = 0; k < t.nk; ++k) {
    double largest = 0.0;
    for (int j = 0; j < t.nj; ++j) {
      for (int i = 0; i < t.ni; ++i) {
        const double moved = (x(i, j, k) - d.grid.nodes(i, j, k)).norm();
        largest = std::max(largest, moved);
        if (d.grid.level_distance(i, k) >= spec.volume_decay) {
          ASSERT_EQ(moved, 0.0);
        }
      }
    }
    EXPECT_LE(largest, previous * (1.0 + 1e-12)) << "level " << k;
    previous = largest;
  }
  EXPECT_EQ(previous, 0.0);  // the far field does not move
  EXPECT_LT(d.deformation.moving_nodes(), d.grid.nodes.size() / 10);
}

TEST(ElevonDeformation, RateIsTheDerivativeWithRespectToDelta) {
  const Deformed& d = paper();
  const double delta = 4.0;
  const double h = 1e-4;
  const Array3<Vec3> up = d.at(delta + h);
  const Array3<Vec3> down = d.at(delta - h);
  Array3<Vec3> rate;
  d.deformation.displacement_rate(delta, rate);
  double largest = 0.0;
  for (std::size_t n = 0; n < rate.size(); ++n) {
    const Vec3 fd = (up.data()[n] - down.data()[n]) / (2.0 * h);
    EXPECT_NEAR(rate.data()[n].x(), fd.x(), 1e-8);
    EXPECT_NEAR(rate.data()[n].z(), fd.z(), 1e-8);
    EXPECT_EQ(rate.data()[n].y(), 0.0);
    largest = std::max(largest, rate.data()[n].norm());
  }
  // The trailing edge moves 0.1 cos(delta) per radian of deflection.
  EXPECT_NEAR(largest, 0.1 * std::cos(delta * kRad) * kRad, 0.3 * 0.1 * kRad);
}

TEST(ElevonDeformation, ZeroDeflectionIsTheUndeformedGrid) {
  const Deformed& d = paper();
  EXPECT_TRUE(d.at(0.0) == d.grid.nodes);
}

TEST(ElevonDeformation, InvalidSettingsAreRefusedNamingTheField) {
  const CoGrid g = generate_c_o_grid(grid_preset("tiny"));
  ElevonSpec spec;
  spec.transition_width = 0.0;
  try {
    ElevonDeformation(g, spec);
    FAIL() << "a zero transition width was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("elevon.transition_width"), std::string::npos);
  }
}

}  // namespace
}  // namespace rollsim::grid
