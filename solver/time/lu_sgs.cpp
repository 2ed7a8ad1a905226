// SPDX-License-Identifier: MIT
#include "time/lu_sgs.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstring>
#include <thread>
#include <vector>

#include "core/lanes.hpp"
#include "core/parallel.hpp"
#include "time/lu_sgs_kernels.hpp"
#include "time/rk5.hpp"

namespace rollsim::time {
namespace {

using lu_sgs_detail::Coupling;

// One row's share of a sweep that does not wait on the row's own increments, formed four cells
// at a time before the recurrence along i runs cell by cell: per cell the reciprocal diagonal,
// the couplings of the lower (forward) or upper (backward) neighbours in j, in k, across the O
// closure and across the wake cut, and the i neighbour's Coupling with whether its face is open.
class RowTerms {
 public:
  enum Quantity {
    kReciprocalDiagonal = 0,
    kJ = 1,
    kK = kJ + 5,
    kClosure = kK + 5,
    kCut = kClosure + 5,
    kS = kCut + 5,
    kVel = kS + 3,
    kV = kVel + 3,
    kVRel,
    kHalfQ2,
    kEnthalpy,
    kRadius,
    kOpen,
    kCount
  };

  explicit RowTerms(int ni) : data_((ni + kLanes - 1) / kLanes * kCount * kLanes) {}

  // Cell i's values, quantity q (component v of a coupling from its first, q = first + v) at
  // [q]. Each group of four cells has its values together, quantity by quantity, so that the
  // recurrence reaches all of a cell's through one pointer.
  struct Cell {
    const double* values;
    double operator[](int quantity) const { return values[quantity * kLanes]; }
  };
  Cell cell(int i) const { return {data_.data() + offset(i)}; }
  void set(int quantity, int i, double x) { data_[offset(i) + quantity * kLanes] = x; }
  // Four cells' values from cell i on, i a multiple of four (the lanes past the row's end fall
  // in its padding).
  void store(int quantity, int i, Lanes x) {
    std::memcpy(data_.data() + offset(i) + quantity * kLanes, &x, sizeof x);
  }
  void store(int first, int i, const Vec5Lanes& x) {
    for (int v = 0; v < 5; ++v) store(first + v, i, x[v]);
  }

 private:
  static std::size_t offset(int i) {
    return static_cast<std::size_t>(i / kLanes * kCount * kLanes + i % kLanes);
  }

  std::vector<double> data_;
};

// How long a sweep's thread polls its neighbour slab before it yields the core.
constexpr int kSpinsBeforeYield = 1000;

// Runs row(j, k, terms) over every row of cells along i, each after all rows holding a lower
// neighbour of one of its cells (forward) or an upper one (backward): the row runs its cells in
// order along i, which is all that fixes a Gauss-Seidel sweep's result. The threads share the k
// range in slabs and pipeline over the j planes, thread t starting plane j once thread t - 1
// has finished it (forward; the reverse backward). Across k inside a slab a thread meets the
// dependencies in its own order. Compared with wavefronts of j + k, which need a barrier after
// each of nj + nk - 1 fronts, the threads wait only on their neighbour slab and at most once per
// plane. The O closure's and the wake cut's connections join two j planes of one slab, the lower
// j the lower neighbour, so the plane order covers them too. Each thread has its own RowTerms.
template <class RowFn>
void pipelined_sweep(int ni, int nj, int nk, bool forward, RowFn&& row) {
  const std::size_t cells = static_cast<std::size_t>(ni) * nj * nk;
  const int max_threads = omp_get_max_threads();
  // Planes finished by each thread, in the sweep's order; a thread's own slot only it writes.
  std::vector<std::atomic<int>> finished(max_threads);
  for (auto& f : finished) f.store(0, std::memory_order_relaxed);
#pragma omp parallel if (worth_threads(cells) && nk > 1)
  {
    const int threads = omp_get_num_threads();
    const int id = omp_get_thread_num();
    const int k_begin = static_cast<int>(static_cast<long>(nk) * id / threads);
    const int k_end = static_cast<int>(static_cast<long>(nk) * (id + 1) / threads);
    // The slab the sweep meets first waits on no one; the others on the slab met before theirs.
    const bool first = forward ? id == 0 : id == threads - 1;
    const int before = forward ? id - 1 : id + 1;
    RowTerms terms(ni);
    for (int plane = 0; plane < nj; ++plane) {
      if (!first) {
        // Spin briefly, then yield: a team larger than the free cores must not starve the
        // thread it waits for.
        int spins = 0;
        while (finished[before].load(std::memory_order_acquire) <= plane) {
          if (spins < kSpinsBeforeYield) {
            ++spins;
          } else {
            std::this_thread::yield();
          }
        }
      }
      const int j = forward ? plane : nj - 1 - plane;
      for (int kk = k_begin; kk < k_end; ++kk) {
        row(j, forward ? kk : k_end - 1 - (kk - k_begin), terms);
      }
      finished[id].store(plane + 1, std::memory_order_release);
    }
  }
}

}  // namespace

double lu_sgs_step(flow::FlowLevel& L, const LuSgs& settings) {
  const int ni = L.block.ci();
  const int nj = L.block.cj();
  const int nk = L.block.ck();
  const grid::Block& g = L.block;
  const grid::Metrics& m = g.metrics;
  const double omega = settings.omega;
  const double gamma = L.gas.gamma;
  const bool moving = !g.face_speed.empty();
  const double diagonal_scale = 1.0 / settings.cfl + omega;
  // With a unit CFL the level's time step is V / (lambda_i + lambda_j + lambda_k).
  const double rms = residual_rms(L, 1.0);

  // The block's inner connections through its ghosts, the O closure (j = nj - 1 to 0) and the
  // wake cut (k = 0 to the partner column), are lower or upper by the cells' order like any other.
  const bool periodic = L.bc.j == bc::Side::kPeriodic;
  const bool wake_cut = L.bc.k_min == bc::Side::kBody;
  // The cell across the wake cut of row (j, 0), lower (forward) or upper; -1 if none.
  const auto cut_partner = [&](int j, bool forward) {
    if (!wake_cut) return -1;
    bool cut = false;
    for (int i = 0; i < ni && !cut; ++i) cut = g.topology.is_cut_face(i, j);
    if (!cut) return -1;
    const int p = g.topology.cut_partner_cell_j(j);
    return (forward ? p < j : p > j) && p >= 0 ? p : -1;
  };

  // The terms of row (j, k) off the chain along i, four cells (n[l], j, k) at a time, each
  // field's row from the pointer to its cell i = 0.
  const auto gather = [](const double* row, const std::array<int, kLanes>& n) {
    return Lanes{row[n[0]], row[n[1]], row[n[2]], row[n[3]]};
  };
  const auto faces = [](const Vec3* row, const std::array<int, kLanes>& n) {
    Vec3Lanes S;
    for (int d = 0; d < 3; ++d)
      S.c[d] = Lanes{row[n[0]][d], row[n[1]][d], row[n[2]][d], row[n[3]][d]};
    return S;
  };
  const auto records = [](const auto* row, const std::array<int, kLanes>& n) {
    return transpose_records(
        row[n[0]].q.data(), row[n[1]].q.data(), row[n[2]].q.data(), row[n[3]].q.data());
  };
  const auto negated = [](const Vec3Lanes& S) { return Vec3Lanes{{-S[0], -S[1], -S[2]}}; };
  // The row of the faces' speeds from face (i_f, j_f, k_f); none (zero) on a fixed grid.
  const auto speed_row = [&](const Array3<double>& speeds, int i_f, int j_f, int k_f) {
    return moving ? &speeds(i_f, j_f, k_f) : nullptr;
  };
  const auto row_terms = [&](int j, int k, bool forward, int cut, RowTerms& terms) {
    // The couplings into `first` of the cells with the neighbours (n[l], j_n, k_n) through the
    // faces (n[l], j_f, k_f) of a direction, negated to be outward from the cells (forward) or not.
    const auto couplings = [&](int first,
                               int j_n,
                               int k_n,
                               const Array3<Vec3>& face,
                               const Array3<double>& speed,
                               int j_f,
                               int k_f,
                               bool negate) {
      const Cons* u = &L.U(0, j_n, k_n);
      const Prim* w = &L.W(0, j_n, k_n);
      const Cons* du = &L.Q(0, j_n, k_n);
      const Vec3* S_row = &face(0, j_f, k_f);
      const double* s_row = speed_row(speed, 0, j_f, k_f);
      for (int i = 0; i < ni; i += kLanes) {
        const std::array<int, kLanes> n = lane_indices(i, ni);
        const Vec3Lanes S = faces(S_row, n);
        const Lanes s = s_row ? gather(s_row, n) : Lanes{};
        terms.store(first,
                    i,
                    lu_sgs_detail::coupling(records(u, n),
                                            records(w, n),
                                            records(du, n),
                                            negate ? negated(S) : S,
                                            negate ? -s : s,
                                            omega,
                                            gamma));
      }
    };
    const int dn = forward ? -1 : 1;  // the direction of the neighbours
    const int f = forward ? 0 : 1;    // the offset of the face to them
    const grid::FaceScalars& v = g.face_speed;
    if (forward ? j > 0 : j < nj - 1) {
      couplings(RowTerms::kJ, j + dn, k, m.face_j, v.j, j + f, k, forward);
    }
    if (forward ? k > 0 : k < nk - 1) {
      couplings(RowTerms::kK, j, k + dn, m.face_k, v.k, j, k + f, forward);
    }
    if (periodic && j == (forward ? nj - 1 : 0)) {
      // Through face j = nj (forward) or j = 0 (backward), outward from the cell.
      couplings(RowTerms::kClosure,
                forward ? 0 : nj - 1,
                k,
                m.face_j,
                v.j,
                forward ? nj : 0,
                k,
                !forward);
    }
    if (cut >= 0) {
      // Through the cut face k = 0, outward from the cell; the cells off the cut get what
      // leaves a sum unchanged: +0 to subtract (forward), -0 to add (backward).
      couplings(RowTerms::kCut, cut, 0, m.face_k, v.k, j, 0, true);
      const double none = forward ? 0.0 : -0.0;
      for (int i = 0; i < ni; ++i) {
        if (g.topology.is_cut_face(i, j)) continue;
        for (int c = 0; c < 5; ++c) terms.set(RowTerms::kCut + c, i, none);
      }
    }

    // V / dt + omega (lambda_i + lambda_j + lambda_k) + c_new V / dtau, and the i neighbour's
    // coupling, past the row's ends that of the end cell's (not used).
    const double* dt_over_volume = &L.dt_over_volume(0, j, k);
    const double* volume = &m.volume(0, j, k);
    const Cons* u = &L.U(0, j, k);
    const Prim* w = &L.W(0, j, k);
    const Vec3* S_row = &m.face_i(f, j, k);
    const double* s_row = speed_row(v.i, f, j, k);
    for (int i = 0; i < ni; i += kLanes) {
      const std::array<int, kLanes> n = lane_indices(i, ni);
      const Lanes radii = 1.0 / gather(dt_over_volume, n);
      terms.store(RowTerms::kReciprocalDiagonal,
                  i,
                  1.0 / (radii * diagonal_scale + L.physical_rate * gather(volume, n)));
      std::array<int, kLanes> neighbour;
      for (int l = 0; l < kLanes; ++l) neighbour[l] = std::clamp(n[l] + dn, 0, ni - 1);
      const Vec5Lanes w_n = records(w, neighbour);
      const Lanes rho_E =
          Lanes{u[neighbour[0]][4], u[neighbour[1]][4], u[neighbour[2]][4], u[neighbour[3]][4]};
      const Vec3Lanes S_face = faces(S_row, n);
      const Vec3Lanes S = forward ? negated(S_face) : S_face;
      const Lanes s_face = s_row ? gather(s_row, n) : Lanes{};
      const Coupling<Lanes> c =
          lu_sgs_detail::coupling_of(rho_E, w_n.c, S.c, forward ? -s_face : s_face, omega, gamma);
      for (int d = 0; d < 3; ++d) {
        terms.store(RowTerms::kS + d, i, c.S[d]);
        terms.store(RowTerms::kVel + d, i, c.vel[d]);
      }
      terms.store(RowTerms::kV, i, c.V);
      terms.store(RowTerms::kVRel, i, c.V_rel);
      terms.store(RowTerms::kHalfQ2, i, c.half_q2);
      terms.store(RowTerms::kEnthalpy, i, c.enthalpy);
      terms.store(RowTerms::kRadius, i, c.radius);
      const LaneMask open = lu_sgs_detail::open_faces(S);
      terms.store(RowTerms::kOpen, i, open ? broadcast(1.0) : Lanes{});
    }
  };

  // The i neighbour's coupling of cell i of the row, applied to the neighbour's increment du.
  const auto i_coupling = [&](const RowTerms::Cell& t, const double* du, double* out) {
    Coupling<double> c;
    for (int d = 0; d < 3; ++d) {
      c.S[d] = t[RowTerms::kS + d];
      c.vel[d] = t[RowTerms::kVel + d];
    }
    c.V = t[RowTerms::kV];
    c.V_rel = t[RowTerms::kVRel];
    c.half_q2 = t[RowTerms::kHalfQ2];
    c.enthalpy = t[RowTerms::kEnthalpy];
    c.radius = t[RowTerms::kRadius];
    lu_sgs_detail::apply(c, du, gamma, out);
  };

  // Q: -R* becomes dU* (forward), then dU (backward), in place. Each cell's sums take their
  // terms in the order i, j, k, O closure, wake cut.
  pipelined_sweep(ni, nj, nk, true, [&](int j, int k, RowTerms& terms) {
    const int cut = k == 0 ? cut_partner(j, true) : -1;
    row_terms(j, k, true, cut, terms);
    const bool closure = periodic && j == nj - 1;
    double du[5] = {};
    for (int i = 0; i < ni; ++i) {
      const RowTerms::Cell t = terms.cell(i);
      double* q = L.Q(i, j, k).q.data();
      double rhs[5];
      for (int v = 0; v < 5; ++v) rhs[v] = -q[v];
      if (i > 0 && t[RowTerms::kOpen] != 0.0) {
        double a[5];
        i_coupling(t, du, a);
        for (int v = 0; v < 5; ++v) rhs[v] -= a[v];
      }
      const auto subtract = [&](int first) {
        for (int v = 0; v < 5; ++v) rhs[v] -= t[first + v];
      };
      if (j > 0) subtract(RowTerms::kJ);
      if (k > 0) subtract(RowTerms::kK);
      if (closure) subtract(RowTerms::kClosure);
      if (cut >= 0) subtract(RowTerms::kCut);
      const double reciprocal = t[RowTerms::kReciprocalDiagonal];
      for (int v = 0; v < 5; ++v) q[v] = du[v] = rhs[v] * reciprocal;
    }
  });
  pipelined_sweep(ni, nj, nk, false, [&](int j, int k, RowTerms& terms) {
    const int cut = k == 0 ? cut_partner(j, false) : -1;
    row_terms(j, k, false, cut, terms);
    const bool closure = periodic && j == 0;
    double du[5] = {};
    for (int i = ni - 1; i >= 0; --i) {
      const RowTerms::Cell t = terms.cell(i);
      double upper[5] = {};
      if (i < ni - 1 && t[RowTerms::kOpen] != 0.0) {
        double a[5];
        i_coupling(t, du, a);
        for (int v = 0; v < 5; ++v) upper[v] += a[v];
      }
      const auto add = [&](int first) {
        for (int v = 0; v < 5; ++v) upper[v] += t[first + v];
      };
      if (j < nj - 1) add(RowTerms::kJ);
      if (k < nk - 1) add(RowTerms::kK);
      if (closure) add(RowTerms::kClosure);
      if (cut >= 0) add(RowTerms::kCut);
      const double reciprocal = t[RowTerms::kReciprocalDiagonal];
      double* q = L.Q(i, j, k).q.data();
      for (int v = 0; v < 5; ++v) q[v] = du[v] = q[v] - upper[v] * reciprocal;
    }
  });

  // A cell whose new state would not be physical keeps its old one (the start from the free
  // stream, before the flow has settled).
#pragma omp parallel for if (worth_threads(L.Q.size()))
  for (int k = 0; k < nk; ++k) {
    for (int j = 0; j < nj; ++j) {
      for (int i = 0; i < ni; ++i) {
        const Cons updated(Vec5(L.U(i, j, k).q + L.Q(i, j, k).q));
        if (admissible(updated, L.gas)) L.U(i, j, k) = updated;
      }
    }
  }
  bc::update_primitives_and_ghosts(L.block, L.bc, L.free_stream, L.gas, L.U, L.W);
  return rms;
}

}  // namespace rollsim::time
