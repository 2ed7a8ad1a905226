// SPDX-License-Identifier: MIT
#include "grid/metrics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <vector>

#include "grid/c_o_grid.hpp"
#include "grid/grid_spec.hpp"
#include "grid/quality.hpp"

namespace rollsim::grid {
namespace {

using Eigen::Matrix3d;

// A lattice of ni x nj x nk nodes at (i h, j h, k h), each node mapped through `map`.
Array3<Vec3> lattice(
    int ni,
    int nj,
    int nk,
    double h,
    const std::function<Vec3(const Vec3&)>& map = [](const Vec3& p) { return p; }) {
  Array3<Vec3> x(ni, nj, nk, Vec3::Zero());
  for (int k = 0; k < nk; ++k) {
    for (int j = 0; j < nj; ++j) {
      for (int i = 0; i < ni; ++i) x(i, j, k) = map(Vec3(i * h, j * h, k * h));
    }
  }
  return x;
}

double sum_of_volumes(const Metrics& m) {
  double sum = 0.0;
  for (double v : m.volume) sum += v;
  return sum;
}

// Sum of the areas of the six faces of cell (i, j, k): the scale of its closure error.
double face_area_scale(const Metrics& m, int i, int j, int k) {
  return m.face_i(i, j, k).norm() + m.face_i(i + 1, j, k).norm() + m.face_j(i, j, k).norm() +
         m.face_j(i, j + 1, k).norm() + m.face_k(i, j, k).norm() + m.face_k(i, j, k + 1).norm();
}

// Volume of the trilinear hexahedron with the cell's eight nodes: the integral of det J over
// the unit cube, exact with 2 x 2 x 2 Gauss points (det J has degree 2 in each variable).
double trilinear_volume(const Array3<Vec3>& x, int i, int j, int k) {
  const double g[2] = {0.5 - 0.5 / std::numbers::sqrt3, 0.5 + 0.5 / std::numbers::sqrt3};
  double volume = 0.0;
  for (double u : g) {
    for (double v : g) {
      for (double w : g) {
        Matrix3d jac = Matrix3d::Zero();
        for (int c = 0; c < 2; ++c) {
          for (int b = 0; b < 2; ++b) {
            for (int a = 0; a < 2; ++a) {
              const Vec3& p = x(i + a, j + b, k + c);
              const double nu = a ? u : 1.0 - u, du = a ? 1.0 : -1.0;
              const double nv = b ? v : 1.0 - v, dv = b ? 1.0 : -1.0;
              const double nw = c ? w : 1.0 - w, dw = c ? 1.0 : -1.0;
              jac.col(0) += p * (du * nv * nw);
              jac.col(1) += p * (nu * dv * nw);
              jac.col(2) += p * (nu * nv * dw);
            }
          }
        }
        volume += 0.125 * jac.determinant();
      }
    }
  }
  return volume;
}

TEST(Metrics, ArraysHaveTheDocumentedShapes) {
  const Metrics m = compute_metrics(lattice(5, 4, 3, 1.0));
  EXPECT_EQ(m.face_i.ni(), 5);
  EXPECT_EQ(m.face_i.nj(), 3);
  EXPECT_EQ(m.face_i.nk(), 2);
  EXPECT_EQ(m.face_j.ni(), 4);
  EXPECT_EQ(m.face_j.nj(), 4);
  EXPECT_EQ(m.face_j.nk(), 2);
  EXPECT_EQ(m.face_k.ni(), 4);
  EXPECT_EQ(m.face_k.nj(), 3);
  EXPECT_EQ(m.face_k.nk(), 3);
  EXPECT_EQ(m.volume.ni(), 4);
  EXPECT_EQ(m.volume.nj(), 3);
  EXPECT_EQ(m.volume.nk(), 2);
}

TEST(Metrics, RegularLatticeHasCubeVolumesAndAxisAlignedFaces) {
  const double h = 0.137;
  const Array3<Vec3> x = lattice(5, 4, 3, h);
  const Metrics m = compute_metrics(x);
  const double h2 = h * h;
  const double h3 = h2 * h;
  for (double v : m.volume) EXPECT_NEAR(v, h3, 1e-15 * h3);
  auto expect_face = [&](const Vec3& s, int axis, const char* family) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(s[c], c == axis ? h2 : 0.0, 1e-15 * h2) << family << " component " << c;
    }
  };
  for (const Vec3& s : m.face_i) expect_face(s, 0, "i face");
  for (const Vec3& s : m.face_j) expect_face(s, 1, "j face");
  for (const Vec3& s : m.face_k) expect_face(s, 2, "k face");
  const double total = 4 * 3 * 2 * h3;
  EXPECT_NEAR(sum_of_volumes(m), total, 1e-14 * total);
  EXPECT_NEAR(boundary_enclosed_volume(x), total, 1e-14 * total);
}

TEST(Metrics, AffineLatticeScalesVolumesByTheDeterminant) {
  Matrix3d a;
  a << 1.2, 0.3, -0.1,  //
      0.2, 0.9, 0.25,   //
      -0.15, 0.1, 1.1;
  const Vec3 b(0.5, -1.3, 2.0);
  const double det = a.determinant();
  ASSERT_GT(det, 0.0);
  const double h = 0.21;
  const Array3<Vec3> x = lattice(5, 4, 3, h, [&](const Vec3& p) { return Vec3(a * p + b); });
  const Metrics m = compute_metrics(x);
  const double v0 = det * h * h * h;
  for (double v : m.volume) EXPECT_NEAR(v, v0, 1e-13 * v0);
  // Face vectors map with the cofactor matrix: S' = det(A) A^-T S.
  const Matrix3d cofactor = det * a.inverse().transpose();
  const double h2 = h * h;
  for (const Vec3& s : m.face_i) EXPECT_LT((s - cofactor.col(0) * h2).norm(), 1e-13 * h2);
  for (const Vec3& s : m.face_j) EXPECT_LT((s - cofactor.col(1) * h2).norm(), 1e-13 * h2);
  for (const Vec3& s : m.face_k) EXPECT_LT((s - cofactor.col(2) * h2).norm(), 1e-13 * h2);
  EXPECT_NEAR(boundary_enclosed_volume(x), 24 * v0, 1e-13 * 24 * v0);
}

TEST(Metrics, MirroredLatticeHasNegativeVolumes) {
  // A left-handed block (i runs along -x): the sign is the orientation, not an absolute value.
  const double h = 0.5;
  const Array3<Vec3> x =
      lattice(3, 3, 3, h, [](const Vec3& p) { return Vec3(-p.x(), p.y(), p.z()); });
  for (double v : compute_metrics(x).volume) EXPECT_NEAR(v, -h * h * h, 1e-15);
}

class PerturbedLattice : public ::testing::Test {
 protected:
  static constexpr int kNi = 9;
  static constexpr int kNj = 8;
  static constexpr int kNk = 7;
  static constexpr double kH = 0.3;

  void SetUp() override {
    std::mt19937 rng(20240611u);
    std::uniform_real_distribution<double> jitter(-0.2 * kH, 0.2 * kH);
    x_ = lattice(kNi, kNj, kNk, kH, [&](const Vec3& p) {
      const double dx = jitter(rng);
      const double dy = jitter(rng);
      const double dz = jitter(rng);
      return Vec3(p + Vec3(dx, dy, dz));
    });
    m_ = compute_metrics(x_);
  }

  Array3<Vec3> x_;
  Metrics m_;
};

TEST_F(PerturbedLattice, EveryCellCloses) {
  double worst = 0.0;
  for (int k = 0; k < kNk - 1; ++k) {
    for (int j = 0; j < kNj - 1; ++j) {
      for (int i = 0; i < kNi - 1; ++i) {
        const double scale = face_area_scale(m_, i, j, k);
        ASSERT_GT(scale, 0.0);
        const double error = closure_vector(m_, i, j, k).norm();
        EXPECT_LE(error, 1e-14 * scale) << "cell " << i << " " << j << " " << k;
        worst = std::max(worst, error / scale);
      }
    }
  }
  EXPECT_LT(worst, 1e-14);
}

TEST_F(PerturbedLattice, CellVolumesAddUpToTheBoundaryEnclosedVolume) {
  const double total = sum_of_volumes(m_);
  const double enclosed = boundary_enclosed_volume(x_);
  EXPECT_NEAR(total, enclosed, 1e-13 * std::abs(enclosed));
  // The perturbation changes the block's volume, so this is not just the lattice volume.
  const double unperturbed = (kNi - 1) * (kNj - 1) * (kNk - 1) * kH * kH * kH;
  EXPECT_GT(std::abs(total - unperturbed), 1e-6 * unperturbed);
  EXPECT_NEAR(total, unperturbed, 0.1 * unperturbed);
}

TEST_F(PerturbedLattice, VolumesAreThoseOfTheTrilinearHexahedra) {
  // The face-centre formula is exact for hexahedra with bilinear faces.
  const double h3 = kH * kH * kH;
  for (int k = 0; k < kNk - 1; ++k) {
    for (int j = 0; j < kNj - 1; ++j) {
      for (int i = 0; i < kNi - 1; ++i) {
        const double v = m_.volume(i, j, k);
        EXPECT_GT(v, 0.0);
        EXPECT_NEAR(v, trilinear_volume(x_, i, j, k), 1e-13 * h3)
            << "cell " << i << " " << j << " " << k;
      }
    }
  }
}

TEST_F(PerturbedLattice, NeighbouringCellsShareTheirFaceVectors) {
  // Moving one interior node changes only the faces and volumes of the eight cells around it.
  Array3<Vec3> moved = x_;
  moved(4, 4, 3) += Vec3(0.05, -0.03, 0.02) * kH;
  const Metrics m2 = compute_metrics(moved);
  for (int k = 0; k < kNk - 1; ++k) {
    for (int j = 0; j < kNj - 1; ++j) {
      for (int i = 0; i < kNi - 1; ++i) {
        const bool touches = (i == 3 || i == 4) && (j == 3 || j == 4) && (k == 2 || k == 3);
        if (touches) {
          EXPECT_NE(m2.volume(i, j, k), m_.volume(i, j, k)) << i << " " << j << " " << k;
        } else {
          EXPECT_EQ(m2.volume(i, j, k), m_.volume(i, j, k)) << i << " " << j << " " << k;
        }
      }
    }
  }
  EXPECT_NEAR(sum_of_volumes(m2), boundary_enclosed_volume(moved), 1e-13 * sum_of_volumes(m2));
  // The block's boundary did not move, so neither did the volume it encloses.
  EXPECT_NEAR(sum_of_volumes(m2), sum_of_volumes(m_), 1e-13 * sum_of_volumes(m_));
}

// The study's grid: shared by the tests below, generated once.
class PaperGridMetrics : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    grid_ = new CoGrid(generate_c_o_grid(grid_preset("paper")));
    metrics_ = new Metrics(compute_metrics(grid_->nodes));
    quality_ = new GridQuality(assess_quality(grid_->nodes, *metrics_, grid_->topology));
  }
  static void TearDownTestSuite() {
    delete quality_;
    delete metrics_;
    delete grid_;
    quality_ = nullptr;
    metrics_ = nullptr;
    grid_ = nullptr;
  }

  static CoGrid* grid_;
  static Metrics* metrics_;
  static GridQuality* quality_;
};

CoGrid* PaperGridMetrics::grid_ = nullptr;
Metrics* PaperGridMetrics::metrics_ = nullptr;
GridQuality* PaperGridMetrics::quality_ = nullptr;

TEST_F(PaperGridMetrics, CellsCloseToRoundOff) {
  EXPECT_EQ(quality_->cells, 71L * 128 * 32);
  EXPECT_LT(quality_->closure_error_max, 1e-13);
  EXPECT_EQ(quality_->nonpositive_volumes, 0);
}

TEST_F(PaperGridMetrics, CellVolumesAddUpToTheBoundaryEnclosedVolume) {
  const double total = sum_of_volumes(*metrics_);
  const double enclosed = boundary_enclosed_volume(grid_->nodes);
  EXPECT_NEAR(total, enclosed, 1e-12 * enclosed);
  EXPECT_NEAR(quality_->volume_sum, enclosed, 1e-12 * enclosed);
}

TEST_F(PaperGridMetrics, DomainVolumeIsThatOfTheParabolicCoordinateBox) {
  // x = (sigma^2 - tau^2) / 2, r = sigma tau: the far field is tau = tau_far, the outflow
  // sigma = sigma_max; the volume element is 2 pi r (sigma^2 + tau^2) d sigma d tau.
  const GridSpec& spec = grid_->spec;
  const double sigma_max = std::sqrt(2.0 * (1.0 + spec.wake_length));
  const double tau_far = std::sqrt(2.0 * spec.farfield_upstream);
  const double s2 = sigma_max * sigma_max;
  const double t2 = tau_far * tau_far;
  const double analytic = 0.25 * std::numbers::pi * s2 * t2 * (s2 + t2);
  // The body (volume below 0.05) is negligible; the polyhedral faces cut the curved boundary.
  EXPECT_NEAR(sum_of_volumes(*metrics_), analytic, 3e-3 * analytic);
}

TEST(Metrics, DomainVolumeConvergesAtSecondOrder) {
  // The shortfall against the parabolic-coordinate box is the polyhedral cut of the curved
  // boundary: it falls about fourfold each time the presets halve the spacing.
  std::vector<double> error;
  for (const char* preset : {"coarse", "medium", "paper"}) {
    const CoGrid g = generate_c_o_grid(grid_preset(preset));
    const double sigma_max = std::sqrt(2.0 * (1.0 + g.spec.wake_length));
    const double tau_far = std::sqrt(2.0 * g.spec.farfield_upstream);
    const double s2 = sigma_max * sigma_max;
    const double t2 = tau_far * tau_far;
    const double analytic = 0.25 * std::numbers::pi * s2 * t2 * (s2 + t2);
    error.push_back(std::abs(sum_of_volumes(compute_metrics(g.nodes)) - analytic) / analytic);
  }
  EXPECT_GT(error[0], 3.0 * error[1]);
  EXPECT_GT(error[1], 3.0 * error[2]);
}

TEST_F(PaperGridMetrics, ApexSingularLineHasZeroAreaFaces) {
  const Array3<Vec3>& nodes = grid_->nodes;
  EXPECT_EQ(quality_->degenerate_faces, static_cast<long>(nodes.nj() - 1) * (nodes.nk() - 1));
  for (int k = 0; k < nodes.nk() - 1; ++k) {
    for (int j = 0; j < nodes.nj() - 1; ++j) {
      const Vec3& s = metrics_->face_i(0, j, k);
      EXPECT_TRUE(s[0] == 0.0 && s[1] == 0.0 && s[2] == 0.0)
          << "face_i(0, " << j << ", " << k << ") = " << s.transpose();
    }
  }
  // The next station's faces are not degenerate.
  for (int j = 0; j < nodes.nj() - 1; ++j) EXPECT_GT(metrics_->face_i(1, j, 1).norm(), 0.0);
}

}  // namespace
}  // namespace rollsim::grid
