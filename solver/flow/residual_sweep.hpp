// SPDX-License-Identifier: MIT
// The face fluxes of a level and the sweep that sums them into each cell's residual.
//
// The sweep visits the cells plane by plane in k, row by row in j, along i, and hands each cell
// the net outward convective flux and the net dissipative flux of its six faces. Every face's
// flux is computed once per sweep (a k-face plane, a j-face row and an i-face line are kept while
// their two cells are visited), so one pass over memory evaluates the whole residual: the
// arrays that do not fit in cache are read once and each cell's result is written once.
// The faces are taken a row at a time, a row being the faces of one direction side by side along
// i, whose stencils' cells are neighbours in storage: four faces at a time in lanes
// (core/lanes.hpp), with the one-face kernels' operations in their order, so that each face's
// flux has the same bits as from those kernels (the central flux of every scheme, the JST and
// the upwind dissipations; the jst-matrix dissipation runs face by face).
// Each cell's sum is taken in one fixed order, (i faces + j faces) + k faces, from fluxes that
// are pure functions of the state, so the result does not depend on the number of threads
// (a thread's first k-face plane is its neighbour's last, computed again, bit for bit).
#pragma once

#include <omp.h>

#include <algorithm>
#include <array>
#include <type_traits>
#include <variant>
#include <vector>

#include "core/parallel.hpp"
#include "flow/flow_level.hpp"

namespace rollsim::flow {
namespace sweep_detail {

// Direction D of the block: cells t = 0 .. n - 1 along lines numbered by (a, b), the other two
// indices in (i, j, k) order; face t lies between cells t - 1 and t.
template <int D>
struct Axis {
  static int n(const grid::Block& g) { return D == 0 ? g.ci() : D == 1 ? g.cj() : g.ck(); }
  static std::array<int, 3> cell(int t, int a, int b) {
    if constexpr (D == 0) return {t, a, b};
    if constexpr (D == 1) return {a, t, b};
    return {a, b, t};
  }
  static const Vec3& face(const grid::Metrics& m, int t, int a, int b) {
    if constexpr (D == 0) return m.face_i(t, a, b);
    if constexpr (D == 1) return m.face_j(a, t, b);
    return m.face_k(a, b, t);
  }
  static double speed(const grid::Block& g, int t, int a, int b) {
    if constexpr (D == 0) return g.speed_i(t, a, b);
    if constexpr (D == 1) return g.speed_j(a, t, b);
    return g.speed_k(a, b, t);
  }
  // The grid speeds of the faces of direction D; empty for a fixed grid.
  static const Array3<double>& speeds(const grid::Block& g) {
    if constexpr (D == 0) return g.face_speed.i;
    if constexpr (D == 1) return g.face_speed.j;
    return g.face_speed.k;
  }
  static bool periodic(const bc::BlockBoundaries& bc) {
    return D == 1 && bc.j == bc::Side::kPeriodic;
  }
};

template <class A, int D>
const auto& at(const A& f, int t, int a, int b) {
  const auto c = Axis<D>::cell(t, a, b);
  return f(c[0], c[1], c[2]);
}

// Whether face t of line (a, b) is a slip wall: the k = 0 body faces outside the wake cut.
template <int D>
bool is_wall(const FlowLevel& L, int t, int a, int b) {
  return D == 2 && t == 0 && bc::is_wall_face(L.block, L.bc, a, b);
}

// The face kernels write their flux in place: returned by value, the five numbers would be read
// back as vectors right after their scalar stores, which stalls on store forwarding.
template <int D>
void central_face(const FlowLevel& L, int t, int a, int b, const Vec3& S, double g, Cons& out) {
  flux::jst_central_flux(at<Field<Cons>, D>(L.U, t - 1, a, b),
                         at<Field<Prim>, D>(L.W, t - 1, a, b),
                         at<Field<Cons>, D>(L.U, t, a, b),
                         at<Field<Prim>, D>(L.W, t, a, b),
                         S,
                         g,
                         out);
}

struct FaceFluxes {
  Cons convective;
  Cons dissipative;
};

// A row of faces of direction D: `count` faces side by side along i, face n at (t + n, a, b) for
// D = 0 and at (t, a + n, b) otherwise, so that the cells at each place of the faces' stencils,
// and the faces' metrics, are neighbours in storage from face to face.
template <int D>
struct FaceRow {
  int t;
  int a;
  int b;
  int count;

  int t_of(int n) const { return D == 0 ? t + n : t; }
  int a_of(int n) const { return D == 0 ? a : a + n; }
  // The record of face 0's cell at offset `m` across the face (m = 0: the cell above it), to
  // which face n adds n.
  template <class T>
  const T* cells(const Field<T>& f, int m) const {
    return &at<Field<T>, D>(f, t + m, a, b);
  }
};

// Four faces of a row at a time: the lanes of a group that runs past the end of the row repeat
// its last face, and their results are not stored. A full group's faces are known at compile
// time to be neighbours, so that their records load from fixed offsets.
template <bool Full>
struct LaneGroup {
  int first;
  int count;

  int face(int l) const { return first + offset(l); }
  bool stored(int l) const { return Full || first + l < count; }
  // Component v of the four faces' records, `group` pointing to the first face's.
  template <class T>
  Lanes of(const T* group, int v) const {
    return Lanes{
        group[offset(0)][v], group[offset(1)][v], group[offset(2)][v], group[offset(3)][v]};
  }
  Lanes of(const double* group) const {
    return Lanes{group[offset(0)], group[offset(1)], group[offset(2)], group[offset(3)]};
  }
  // The four faces' states (Cons or Prim), `group` pointing to the first face's.
  template <class T>
  Vec5Lanes state(const T* group) const {
    const auto record = [&](int l) { return group[offset(l)].q.data(); };
    return transpose_records(record(0), record(1), record(2), record(3));
  }

 private:
  int offset(int l) const { return Full ? l : std::min(l, count - 1 - first); }
};

template <class GroupFn>
void for_lane_groups(int count, GroupFn&& group) {
  int first = 0;
  for (; first + kLanes <= count; first += kLanes) group(LaneGroup<true>{first, count});
  if (first < count) group(LaneGroup<false>{first, count});
}

// The lanes whose face is open (not collapsed: S != 0, as !S.isZero(0.0)) and no slip wall.
template <int D, bool Full>
LaneMask open_faces(const FlowLevel& L,
                    const FaceRow<D>& row,
                    const LaneGroup<Full>& lanes,
                    const Vec3Lanes& area) {
  LaneMask open = (area[0] != 0.0) | (area[1] != 0.0) | (area[2] != 0.0);
  if (D == 2 && row.t == 0) {  // is_wall's row
    for (int l = 0; l < kLanes; ++l) {
      if (is_wall<D>(L, row.t, row.a_of(lanes.face(l)), row.b)) open[l] = 0;
    }
  }
  return open;
}

// The convective fluxes of a row: the central flux four faces at a time (the same bits as
// central_face), then in place of theirs a collapsed face's zero and a slip wall's pressure flux
// (0, p_w S, p_w x_t . S).
template <int D>
void convective_row(const FlowLevel& L, const FaceRow<D>& row, FaceFluxes* out) {
  const Cons* u_l = row.cells(L.U, -1);
  const Cons* u_r = row.cells(L.U, 0);
  const Prim* w_l = row.cells(L.W, -1);
  const Prim* w_r = row.cells(L.W, 0);
  const Vec3* S = &Axis<D>::face(L.block.metrics, row.t, row.a, row.b);
  const bool moving = !L.block.face_speed.empty();
  const double* g =
      moving ? &at<Array3<double>, D>(Axis<D>::speeds(L.block), row.t, row.a, row.b) : nullptr;
  for_lane_groups(row.count, [&](const auto lanes) {
    const int n = lanes.first;
    const Vec3Lanes area{{lanes.of(S + n, 0), lanes.of(S + n, 1), lanes.of(S + n, 2)}};
    const Vec5Lanes f = flux::jst_central_flux(lanes.of(u_l + n, 4),
                                               lanes.state(w_l + n),
                                               lanes.of(u_r + n, 4),
                                               lanes.state(w_r + n),
                                               area,
                                               moving ? lanes.of(g + n) : broadcast(0.0));
    const LaneMask collapsed = (area[0] == 0.0) & (area[1] == 0.0) & (area[2] == 0.0);
    for (int v = 0; v < 5; ++v) {
      const Lanes q = collapsed ? broadcast(0.0) : f[v];  // a collapsed face carries no flux
      for (int l = 0; l < kLanes; ++l) {
        if (lanes.stored(l)) out[n + l].convective.q[v] = q[l];
      }
    }
  });
  if (D == 2 && row.t == 0) {  // is_wall's row
    for (int n = 0; n < row.count; ++n) {
      if (!S[n].isZero(0.0) && is_wall<D>(L, row.t, row.a_of(n), row.b)) {
        // D = 2: (a, b) = (i, j)
        const double p = bc::wall_pressure(L.block, L.bc, L.W, L.gas, row.a_of(n), row.b);
        out[n].convective = Cons(0.0, p * S[n], p * (moving ? g[n] : 0.0));
      }
    }
  }
}

// The Martinelli-scaled radius of the cell on the far side of face t in direction D for a
// ghost cell: the cell itself where the ghost is a copy of a block cell (the O closure, the wake
// cut), otherwise the interior neighbour.
template <int D>
double ghost_phi(const FlowLevel& L, int t, int a, int b, int n) {
  if (D == 2 && t == 0 && L.bc.k_min == bc::Side::kBody && L.block.topology.is_cut_face(a, b)) {
    return L.phi(a, L.block.topology.cut_partner_cell_j(b), 0)[2];
  }
  return at<Array3<Vec3>, D>(L.phi, t == 0 ? 0 : n - 1, a, b)[D];
}

// The JST face sensor of face t in direction D: the larger of its two cells' pressure sensors.
template <int D>
double face_sensor(const FlowLevel& L, int t, int a, int b) {
  const auto sensor = [&](int c) {
    return flux::jst_pressure_sensor(at<Field<Prim>, D>(L.W, c - 1, a, b).p(),
                                     at<Field<Prim>, D>(L.W, c, a, b).p(),
                                     at<Field<Prim>, D>(L.W, c + 1, a, b).p());
  };
  return flux::jst_face_sensor(sensor(t - 1), sensor(t));
}

// The average of L.phi in direction D over the two cells of face t.
template <int D>
double face_phi(const FlowLevel& L, int t, int a, int b) {
  const int n = Axis<D>::n(L.block);
  const bool periodic = Axis<D>::periodic(L.bc);
  const bool left_real = periodic || t > 0;
  const bool right_real = t < n;
  const double phi_l = left_real ? at<Array3<Vec3>, D>(L.phi, t > 0 ? t - 1 : n - 1, a, b)[D]
                                 : ghost_phi<D>(L, t, a, b, n);
  const double phi_r =
      right_real ? at<Array3<Vec3>, D>(L.phi, t, a, b)[D] : ghost_phi<D>(L, t, a, b, n);
  return 0.5 * (phi_l + phi_r);
}

// The JST dissipation of a row, four faces at a time: the same bits as jst_dissipation of each
// face with its face_phi and face_sensor, and zero on walls and collapsed faces.
template <int D>
void jst_dissipative_row(const FlowLevel& L,
                         const flux::Jst& s,
                         const FaceRow<D>& row,
                         FaceFluxes* out) {
  // The stencil's cells, from two below the face to one above it.
  std::array<const Cons*, 4> u;
  std::array<const Prim*, 4> w;
  for (int m = 0; m < 4; ++m) {
    u[m] = row.cells(L.U, m - 2);
    w[m] = row.cells(L.W, m - 2);
  }
  const Vec3* S = &Axis<D>::face(L.block.metrics, row.t, row.a, row.b);
  const int n_cells = Axis<D>::n(L.block);
  const bool periodic = Axis<D>::periodic(L.bc);
  for_lane_groups(row.count, [&](const auto lanes) {
    const int n = lanes.first;
    const LaneMask open =
        open_faces(L, row, lanes, {{lanes.of(S + n, 0), lanes.of(S + n, 1), lanes.of(S + n, 2)}});
    // face_phi's average, in lanes where both cells of every face are block cells; the faces of
    // the block's boundary take their ghosts' values face by face.
    Lanes lambda;
    const int t_first = row.t_of(n);
    if ((t_first > 0 || periodic) && row.t_of(lanes.face(kLanes - 1)) < n_cells) {
      const int t_left = t_first > 0 ? t_first - 1 : n_cells - 1;
      const Vec3* phi_l = &at<Array3<Vec3>, D>(L.phi, t_left, row.a_of(n), row.b);
      const Vec3* phi_r = &at<Array3<Vec3>, D>(L.phi, t_first, row.a_of(n), row.b);
      lambda = 0.5 * (lanes.of(phi_l, D) + lanes.of(phi_r, D));
    } else {
      for (int l = 0; l < kLanes; ++l) {
        const int f = lanes.face(l);
        lambda[l] = open[l] ? face_phi<D>(L, row.t_of(f), row.a_of(f), row.b) : 0.0;
      }
    }
    Lanes nu = broadcast(1.0);
    if (s.pressure_sensor) {
      const Lanes p0 = lanes.of(w[0] + n, 4);
      const Lanes p1 = lanes.of(w[1] + n, 4);
      const Lanes p2 = lanes.of(w[2] + n, 4);
      const Lanes p3 = lanes.of(w[3] + n, 4);
      nu = flux::jst_face_sensor(flux::jst_pressure_sensor(p0, p1, p2),
                                 flux::jst_pressure_sensor(p1, p2, p3));
    }
    const Vec5Lanes d = flux::jst_dissipation(s.coeffs,
                                              lambda,
                                              nu,
                                              lanes.state(u[0] + n),
                                              lanes.state(u[1] + n),
                                              lanes.state(u[2] + n),
                                              lanes.state(u[3] + n));
    for (int v = 0; v < 5; ++v) {
      const Lanes q = open ? d[v] : broadcast(0.0);
      for (int l = 0; l < kLanes; ++l) {
        if (lanes.stored(l)) out[n + l].dissipative.q[v] = q[l];
      }
    }
  });
}

// The scalar scheme's coefficient, shared out over the waves by |A| of the face's average state.
template <int D>
void dissipative_face(
    const FlowLevel& L, const flux::JstMatrix& s, int t, int a, int b, Cons& out) {
  const Vec3& S = Axis<D>::face(L.block.metrics, t, a, b);
  if (S.isZero(0.0) || is_wall<D>(L, t, a, b)) {
    out = Cons();
    return;
  }
  out = flux::jst_matrix_dissipation(s.coeffs,
                                     s.floors,
                                     face_phi<D>(L, t, a, b),
                                     face_sensor<D>(L, t, a, b),
                                     at<Field<Cons>, D>(L.U, t - 2, a, b),
                                     at<Field<Cons>, D>(L.U, t - 1, a, b),
                                     at<Field<Cons>, D>(L.U, t, a, b),
                                     at<Field<Cons>, D>(L.U, t + 1, a, b),
                                     at<Field<Prim>, D>(L.W, t - 1, a, b),
                                     at<Field<Prim>, D>(L.W, t, a, b),
                                     S,
                                     Axis<D>::speed(L.block, t, a, b),
                                     L.gas);
}

// The upwind scheme's dissipation of a row, four faces at a time: the central flux minus Roe's
// flux of the (MUSCL) face states, the same bits as roe_flux and muscl_face_states of each face,
// and zero on walls and collapsed faces. With `convective` the row's central fluxes are already
// in `out`, and off walls and collapsed faces they are the ones this takes.
template <int D>
void upwind_dissipative_row(const FlowLevel& L,
                            const flux::Upwind& s,
                            const FaceRow<D>& row,
                            bool convective,
                            FaceFluxes* out) {
  // The stencil's cells, from two below the face to one above it.
  std::array<const Prim*, 4> w;
  for (int m = 0; m < 4; ++m) w[m] = row.cells(L.W, m - 2);
  const Cons* u_l = row.cells(L.U, -1);
  const Cons* u_r = row.cells(L.U, 0);
  const Vec3* S = &Axis<D>::face(L.block.metrics, row.t, row.a, row.b);
  const bool moving = !L.block.face_speed.empty();
  const double* g =
      moving ? &at<Array3<double>, D>(Axis<D>::speeds(L.block), row.t, row.a, row.b) : nullptr;
  for_lane_groups(row.count, [&](const auto lanes) {
    const int n = lanes.first;
    const Vec3Lanes area{{lanes.of(S + n, 0), lanes.of(S + n, 1), lanes.of(S + n, 2)}};
    const LaneMask open = open_faces(L, row, lanes, area);
    const Lanes speed = moving ? lanes.of(g + n) : broadcast(0.0);
    const Vec5Lanes w_l = lanes.state(w[1] + n);
    const Vec5Lanes w_r = lanes.state(w[2] + n);
    const auto central_of = [&](int l) { return out[lanes.face(l)].convective.q.data(); };
    const Vec5Lanes central =
        convective ? transpose_records(central_of(0), central_of(1), central_of(2), central_of(3))
                   : flux::jst_central_flux(
                         lanes.of(u_l + n, 4), w_l, lanes.of(u_r + n, 4), w_r, area, speed);
    Vec5Lanes roe;
    if (s.first_order) {
      roe = flux::roe_flux(w_l, w_r, area, speed, L.gas, s.roe);
    } else {
      const flux::FaceStateLanes face =
          flux::muscl_face_states(lanes.state(w[0] + n), w_l, w_r, lanes.state(w[3] + n), s.muscl);
      roe = flux::roe_flux(face.left, face.right, area, speed, L.gas, s.roe);
    }
    for (int v = 0; v < 5; ++v) {
      const Lanes q = open ? central[v] - roe[v] : broadcast(0.0);
      for (int l = 0; l < kLanes; ++l) {
        if (lanes.stored(l)) out[n + l].dissipative.q[v] = q[l];
      }
    }
  });
}

// Per-thread face buffers, kept between sweeps so that no sweep allocates.
struct Buffers {
  std::vector<FaceFluxes> k_plane;  // the k faces below the current plane, row by row
  std::vector<FaceFluxes> k_row;    // the k faces above the current row
  std::vector<FaceFluxes> j_low;    // the j faces below the current row
  std::vector<FaceFluxes> j_high;   // the j faces above it
  std::vector<FaceFluxes> j_first;  // face row j = 0, which is also row nj when j is periodic
  std::vector<FaceFluxes> i_line;   // the ni + 1 i faces of the current row
};

// Buffers only grow: the levels of a multigrid cycle take turns, and shrinking and growing a
// vector again would clear the regrown part each time.
inline Buffers& thread_buffers(int ni, int nj) {
  thread_local Buffers b;
  const auto at_least = [](std::vector<FaceFluxes>& v, std::size_t n) {
    if (v.size() < n) v.resize(n);
  };
  at_least(b.k_plane, static_cast<std::size_t>(ni) * nj);
  for (auto* v : {&b.k_row, &b.j_low, &b.j_high, &b.j_first}) at_least(*v, ni);
  at_least(b.i_line, ni + 1);
  return b;
}

// Dissipative says at compile time whether D is evaluated (the stages without it skip its sums
// and hand over zero); without `dissipation` it must be false.
template <bool Dissipative, class S, class CellFn>
void sweep_with(const FlowLevel& L, bool convective, const S* dissipation, CellFn& cell) {
  const int ni = L.block.ci();
  const int nj = L.block.cj();
  const int nk = L.block.ck();
  const bool periodic_j = Axis<1>::periodic(L.bc);
  // The fluxes of a row of `count` faces into f[0 .. count - 1] (FaceRow); a convective part not
  // asked for is zero. The JST and upwind dissipations run a row at a time, jst-matrix's face by
  // face.
  const auto face_row =
      [&]<int D>(std::integral_constant<int, D>, int t, int a, int b, int count, FaceFluxes* f) {
        const FaceRow<D> row{t, a, b, count};
        if (convective) {
          convective_row(L, row, f);
        } else {
          for (int n = 0; n < count; ++n) f[n].convective = Cons();
        }
        if constexpr (Dissipative && std::is_same_v<S, flux::Jst>) {
          jst_dissipative_row(L, *dissipation, row, f);
        } else if constexpr (Dissipative && std::is_same_v<S, flux::Upwind>) {
          upwind_dissipative_row(L, *dissipation, row, convective, f);
        } else if constexpr (Dissipative) {
          for (int n = 0; n < count; ++n) {
            dissipative_face<D>(L, *dissipation, row.t_of(n), row.a_of(n), b, f[n].dissipative);
          }
        }
      };
  constexpr std::integral_constant<int, 0> along_i;
  constexpr std::integral_constant<int, 1> along_j;
  constexpr std::integral_constant<int, 2> along_k;
#pragma omp parallel if (worth_threads(static_cast <std::size_t>(ni) * nj * nk))
  {
    const int threads = omp_get_num_threads();
    const int id = omp_get_thread_num();
    const int k_begin = static_cast<int>(static_cast<long>(nk) * id / threads);
    const int k_end = static_cast<int>(static_cast<long>(nk) * (id + 1) / threads);
    Buffers& buf = thread_buffers(ni, nj);
    if (k_begin < k_end) {
      for (int j = 0; j < nj; ++j) face_row(along_k, k_begin, 0, j, ni, &buf.k_plane[ni * j]);
    }
    for (int k = k_begin; k < k_end; ++k) {
      face_row(along_j, 0, 0, k, ni, buf.j_low.data());
      if (periodic_j) std::copy_n(buf.j_low.begin(), ni, buf.j_first.begin());
      for (int j = 0; j < nj; ++j) {
        if (periodic_j && j == nj - 1) {
          std::copy_n(buf.j_first.begin(), ni, buf.j_high.begin());
        } else {
          face_row(along_j, j + 1, 0, k, ni, buf.j_high.data());
        }
        face_row(along_i, 0, j, k, ni + 1, buf.i_line.data());
        face_row(along_k, k + 1, 0, j, ni, buf.k_row.data());
        FaceFluxes* below = &buf.k_plane[static_cast<std::size_t>(ni) * j];
        for (int i = 0; i < ni; ++i) {
          const FaceFluxes& i0 = buf.i_line[i];
          const FaceFluxes& i1 = buf.i_line[i + 1];
          const FaceFluxes& j0 = buf.j_low[i];
          const FaceFluxes& j1 = buf.j_high[i];
          const FaceFluxes& k1 = buf.k_row[i];
          const Cons q = ((i1.convective - i0.convective) + (j1.convective - j0.convective)) +
                         (k1.convective - below[i].convective);
          if constexpr (Dissipative) {
            const Cons d = ((i1.dissipative - i0.dissipative) + (j1.dissipative - j0.dissipative)) +
                           (k1.dissipative - below[i].dissipative);
            cell(i, j, k, q, d);
          } else {
            cell(i, j, k, q, Cons());
          }
          below[i] = k1;
        }
        std::swap(buf.j_low, buf.j_high);
      }
    }
  }
}

template <class S, class CellFn>
void sweep(const FlowLevel& L, bool convective, const S* dissipation, CellFn& cell) {
  if (dissipation != nullptr) {
    sweep_with<true>(L, convective, dissipation, cell);
  } else {
    sweep_with<false>(L, convective, dissipation, cell);
  }
}

}  // namespace sweep_detail

// Which parts of the residual a sweep evaluates; the other part is handed over as zero.
struct ResidualParts {
  bool convective = true;
  bool dissipative = true;
};

// Calls cell(i, j, k, Q, D) once for every cell of the level, with Q its net outward convective
// flux and D its net dissipative flux (R = Q - D), from the current U, W, their ghosts and the
// radii of update_time_step. Cells run in parallel (whole k planes per thread), so `cell` may
// write only to cell (i, j, k) and to per-plane accumulators of plane k.
template <class CellFn>
void sweep_residual(const FlowLevel& L, ResidualParts parts, CellFn&& cell) {
  std::visit(
      [&](const auto& s) {
        sweep_detail::sweep(L, parts.convective, parts.dissipative ? &s : nullptr, cell);
      },
      L.scheme);
}

}  // namespace rollsim::flow
