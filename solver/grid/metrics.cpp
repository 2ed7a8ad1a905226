// SPDX-License-Identifier: MIT
#include "grid/metrics.hpp"

#include <array>

#include "core/lanes.hpp"
#include "core/parallel.hpp"

namespace rollsim::grid {
namespace {

// Face a-b-c-d in counter-clockwise order seen from the side it points to.
Vec3 face_vector(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return 0.5 * (c - a).cross(d - b);
}

Vec3 face_centre(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return 0.25 * (a + b + c + d);
}

struct Quad {
  Vec3 a, b, c, d;
};

// The three face families at node (i, j, k), each in the orientation of its positive index.
Quad i_face(const Array3<Vec3>& x, int i, int j, int k) {
  return {x(i, j, k), x(i, j + 1, k), x(i, j + 1, k + 1), x(i, j, k + 1)};
}
Quad j_face(const Array3<Vec3>& x, int i, int j, int k) {
  return {x(i, j, k), x(i, j, k + 1), x(i + 1, j, k + 1), x(i + 1, j, k)};
}
Quad k_face(const Array3<Vec3>& x, int i, int j, int k) {
  return {x(i, j, k), x(i + 1, j, k), x(i + 1, j + 1, k), x(i, j + 1, k)};
}

Vec3 vector_of(const Quad& f) { return face_vector(f.a, f.b, f.c, f.d); }

// x_c . S over a face, with x measured from `origin` to keep round-off small.
double flux_of_position(const Quad& f, const Vec3& origin) {
  return (face_centre(f.a, f.b, f.c, f.d) - origin).dot(vector_of(f));
}

// The same face at four consecutive positions along i.
struct QuadLanes {
  Vec3Lanes a, b, c, d;
};

// The faces face(x, n) of the lanes' indices n.
template <class FaceAt>
QuadLanes quad_lanes(const FaceAt& face, const Array3<Vec3>& x, const std::array<int, kLanes>& n) {
  const Quad q[kLanes] = {face(x, n[0]), face(x, n[1]), face(x, n[2]), face(x, n[3])};
  const auto corner = [&](Vec3 Quad::*p) {
    Vec3Lanes r;
    for (int d = 0; d < 3; ++d)
      r.c[d] = Lanes{(q[0].*p)[d], (q[1].*p)[d], (q[2].*p)[d], (q[3].*p)[d]};
    return r;
  };
  return {corner(&Quad::a), corner(&Quad::b), corner(&Quad::c), corner(&Quad::d)};
}

// The hexahedron between a face's old and new positions, by Davies and Salmond's three triple
// products: the exact volume of the trilinear hexahedron, which is also what the divergence
// theorem over its bilinear faces gives (the cell volumes' formula), at half the cross products.
// Corners numbered in binary: bit 0 along a-b, bit 1 along a-d, bit 2 from old to new. Four faces
// at a time, each with the bits of the same expression on Vec3 (Eigen's orders of dot and cross).
Lanes swept_volume(const QuadLanes& from, const QuadLanes& to) {
  const Vec3Lanes& x0 = from.a;
  const Vec3Lanes& x1 = from.b;
  const Vec3Lanes& x2 = from.d;
  const Vec3Lanes& x3 = from.c;
  const Vec3Lanes& x4 = to.a;
  const Vec3Lanes& x5 = to.b;
  const Vec3Lanes& x6 = to.d;
  const Vec3Lanes& x7 = to.c;
  const Vec3Lanes d72 = x7 - x2;
  const Vec3Lanes d74 = x7 - x4;
  return (dot(((x7 - x1) + x6) - x0, cross(d72, x3 - x0)) +
          dot(x6 - x0, cross((d72 + x5) - x0, d74)) +
          dot(x7 - x1, cross(x5 - x0, (d74 + x3) - x0))) /
         12.0;
}

}  // namespace

FaceScalars swept_volumes(const Array3<Vec3>& from, const Array3<Vec3>& to) {
  const int ni = from.ni();
  const int nj = from.nj();
  const int nk = from.nk();
  FaceScalars v{Array3<double>(ni, nj - 1, nk - 1, 0.0),
                Array3<double>(ni - 1, nj, nk - 1, 0.0),
                Array3<double>(ni - 1, nj - 1, nk, 0.0)};
  // The `count` faces of a row, four at a time (the last group repeats its last face in the
  // lanes past the end, which are not stored).
  const auto row = [&](int count, const auto& face, const auto& out) {
    for (int i = 0; i < count; i += kLanes) {
      const std::array<int, kLanes> n = lane_indices(i, count);
      const Lanes swept = swept_volume(quad_lanes(face, from, n), quad_lanes(face, to, n));
      for (int l = 0; l < kLanes && i + l < count; ++l) out(i + l) = swept[l];
    }
  };
#pragma omp parallel for if (worth_threads(from.size()))
  for (int k = 0; k < nk; ++k) {
    for (int j = 0; j < nj; ++j) {
      if (j < nj - 1 && k < nk - 1) {
        row(
            ni,
            [&](const Array3<Vec3>& x, int i) { return i_face(x, i, j, k); },
            [&](int i) -> double& { return v.i(i, j, k); });
      }
      if (k < nk - 1) {
        row(
            ni - 1,
            [&](const Array3<Vec3>& x, int i) { return j_face(x, i, j, k); },
            [&](int i) -> double& { return v.j(i, j, k); });
      }
      if (j < nj - 1) {
        row(
            ni - 1,
            [&](const Array3<Vec3>& x, int i) { return k_face(x, i, j, k); },
            [&](int i) -> double& { return v.k(i, j, k); });
      }
    }
  }
  return v;
}

Metrics compute_metrics(const Array3<Vec3>& x) {
  const int ni = x.ni();
  const int nj = x.nj();
  const int nk = x.nk();
  Metrics m{Array3<Vec3>(ni, nj - 1, nk - 1, Vec3::Zero()),
            Array3<Vec3>(ni - 1, nj, nk - 1, Vec3::Zero()),
            Array3<Vec3>(ni - 1, nj - 1, nk, Vec3::Zero()),
            Array3<double>(ni - 1, nj - 1, nk - 1, 0.0)};
#pragma omp parallel for if (worth_threads(x.size()))
  for (int k = 0; k < nk; ++k) {
    for (int j = 0; j < nj; ++j) {
      for (int i = 0; i < ni; ++i) {
        if (j < nj - 1 && k < nk - 1) m.face_i(i, j, k) = vector_of(i_face(x, i, j, k));
        if (i < ni - 1 && k < nk - 1) m.face_j(i, j, k) = vector_of(j_face(x, i, j, k));
        if (i < ni - 1 && j < nj - 1) m.face_k(i, j, k) = vector_of(k_face(x, i, j, k));
      }
    }
  }
#pragma omp parallel for if (worth_threads(x.size()))
  for (int k = 0; k < nk - 1; ++k) {
    for (int j = 0; j < nj - 1; ++j) {
      for (int i = 0; i < ni - 1; ++i) {
        // The divergence theorem over the six faces, with the face vectors already computed.
        const Vec3& o = x(i, j, k);
        const auto flux = [&](const Quad& f, const Vec3& S) {
          return (face_centre(f.a, f.b, f.c, f.d) - o).dot(S);
        };
        const double sum = flux(i_face(x, i + 1, j, k), m.face_i(i + 1, j, k)) -
                           flux(i_face(x, i, j, k), m.face_i(i, j, k)) +
                           flux(j_face(x, i, j + 1, k), m.face_j(i, j + 1, k)) -
                           flux(j_face(x, i, j, k), m.face_j(i, j, k)) +
                           flux(k_face(x, i, j, k + 1), m.face_k(i, j, k + 1)) -
                           flux(k_face(x, i, j, k), m.face_k(i, j, k));
        m.volume(i, j, k) = sum / 3.0;
      }
    }
  }
  return m;
}

Vec3 closure_vector(const Metrics& m, int i, int j, int k) {
  return m.face_i(i + 1, j, k) - m.face_i(i, j, k) + m.face_j(i, j + 1, k) - m.face_j(i, j, k) +
         m.face_k(i, j, k + 1) - m.face_k(i, j, k);
}

double boundary_enclosed_volume(const Array3<Vec3>& x) {
  const int ni = x.ni();
  const int nj = x.nj();
  const int nk = x.nk();
  const Vec3 origin = x(0, 0, 0);
  double sum = 0.0;
  for (int k = 0; k < nk - 1; ++k) {
    for (int j = 0; j < nj - 1; ++j) {
      sum += flux_of_position(i_face(x, ni - 1, j, k), origin) -
             flux_of_position(i_face(x, 0, j, k), origin);
    }
  }
  for (int k = 0; k < nk - 1; ++k) {
    for (int i = 0; i < ni - 1; ++i) {
      sum += flux_of_position(j_face(x, i, nj - 1, k), origin) -
             flux_of_position(j_face(x, i, 0, k), origin);
    }
  }
  for (int j = 0; j < nj - 1; ++j) {
    for (int i = 0; i < ni - 1; ++i) {
      sum += flux_of_position(k_face(x, i, j, nk - 1), origin) -
             flux_of_position(k_face(x, i, j, 0), origin);
    }
  }
  return sum / 3.0;
}

}  // namespace rollsim::grid
