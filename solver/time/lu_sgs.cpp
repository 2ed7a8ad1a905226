// SPDX-License-Identifier: MIT
#include "time/lu_sgs.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>
#include <vector>

#include "core/parallel.hpp"
#include "time/rk5.hpp"

namespace rollsim::time {
namespace {

// The neighbour's term (A dU - omega lambda dU) / 2 of the implicit operator: neighbour state
// (U, W) with increment dU, face S outward from the cell being updated and moving with
// g = x_t . S, A the Jacobian of its flux through S and lambda its spectral radius. Zero across a
// collapsed face.
// Inlined and component by component: as a call returning five numbers, each was stored and
// read back as vectors by the sweep, which stalls on store forwarding.
[[gnu::always_inline]] inline Vec5 coupling(const Cons& u,
                                            const Prim& w,
                                            const Vec5& du,
                                            const Vec3& S,
                                            double g,
                                            double omega,
                                            const Gas& gas) {
  if (S.isZero(0.0)) return Vec5::Zero();
  const Vec5 dF = euler_flux_differential(u, w, du, S, g, gas);
  const double radius = omega * spectral_radius(w, S, g, gas);
  Vec5 c;
  for (int v = 0; v < 5; ++v) c[v] = 0.5 * (dF[v] - radius * du[v]);
  return c;
}

// How long a sweep's thread polls its neighbour slab before it yields the core.
constexpr int kSpinsBeforeYield = 1000;

// Runs cell(i, j, k) over every cell, each after all of its lower neighbours (forward) or all
// of its upper ones (backward), which is all that fixes a Gauss-Seidel sweep's result: the
// threads share the k range in slabs and pipeline over the j planes, thread t starting plane j
// once thread t - 1 has finished it (forward; the reverse backward). Along i and j, and across k
// inside a slab, a thread meets the dependencies in its own order. Compared with wavefronts of
// j + k, which need a barrier after each of nj + nk - 1 fronts, the threads wait only on their
// neighbour slab and at most once per plane. The O closure's and the wake cut's connections join
// two j planes of one slab, the lower j the lower neighbour, so the plane order covers them too.
template <class CellFn>
void pipelined_sweep(int ni, int nj, int nk, bool forward, CellFn&& cell) {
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
        const int k = forward ? kk : k_end - 1 - (kk - k_begin);
        if (forward) {
          for (int i = 0; i < ni; ++i) cell(i, j, k);
        } else {
          for (int i = ni - 1; i >= 0; --i) cell(i, j, k);
        }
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
  // With a unit CFL the level's time step is V / (lambda_i + lambda_j + lambda_k).
  const double rms = residual_rms(L, 1.0);

  // V / dt + omega (lambda_i + lambda_j + lambda_k) + c_new V / dtau.
  const auto diagonal = [&](int i, int j, int k) {
    const double radii = 1.0 / L.dt_over_volume(i, j, k);
    return radii * (1.0 / settings.cfl + omega) + L.physical_rate * m.volume(i, j, k);
  };
  const auto neighbour = [&](int i, int j, int k, const Vec3& S, double speed) {
    return coupling(L.U(i, j, k), L.W(i, j, k), L.Q(i, j, k).q, S, speed, omega, L.gas);
  };

  // The block's inner connections through its ghosts, the O closure (j = nj - 1 to 0) and the
  // wake cut (k = 0 to the partner column), are lower or upper by the cells' order like any other.
  const bool periodic = L.bc.j == bc::Side::kPeriodic;
  const auto cut_partner = [&](int i, int j) {
    const bool cut = L.bc.k_min == bc::Side::kBody && g.topology.is_cut_face(i, j);
    return cut ? g.topology.cut_partner_cell_j(j) : -1;
  };

  // Q: -R* becomes dU* (forward), then dU (backward), in place.
  pipelined_sweep(ni, nj, nk, true, [&](int i, int j, int k) {
    Vec5 rhs = -L.Q(i, j, k).q;
    if (i > 0) rhs -= neighbour(i - 1, j, k, -m.face_i(i, j, k), -g.speed_i(i, j, k));
    if (j > 0) rhs -= neighbour(i, j - 1, k, -m.face_j(i, j, k), -g.speed_j(i, j, k));
    if (k > 0) rhs -= neighbour(i, j, k - 1, -m.face_k(i, j, k), -g.speed_k(i, j, k));
    if (periodic && j == nj - 1) rhs -= neighbour(i, 0, k, m.face_j(i, nj, k), g.speed_j(i, nj, k));
    if (k == 0) {
      const int p = cut_partner(i, j);
      if (p >= 0 && p < j) rhs -= neighbour(i, p, 0, -m.face_k(i, j, 0), -g.speed_k(i, j, 0));
    }
    L.Q(i, j, k).q = rhs * (1.0 / diagonal(i, j, k));
  });
  pipelined_sweep(ni, nj, nk, false, [&](int i, int j, int k) {
    Vec5 upper = Vec5::Zero();
    if (i < ni - 1) upper += neighbour(i + 1, j, k, m.face_i(i + 1, j, k), g.speed_i(i + 1, j, k));
    if (j < nj - 1) upper += neighbour(i, j + 1, k, m.face_j(i, j + 1, k), g.speed_j(i, j + 1, k));
    if (k < nk - 1) upper += neighbour(i, j, k + 1, m.face_k(i, j, k + 1), g.speed_k(i, j, k + 1));
    if (periodic && j == 0)
      upper += neighbour(i, nj - 1, k, -m.face_j(i, 0, k), -g.speed_j(i, 0, k));
    if (k == 0) {
      const int p = cut_partner(i, j);
      if (p > j) upper += neighbour(i, p, 0, -m.face_k(i, j, 0), -g.speed_k(i, j, 0));
    }
    L.Q(i, j, k).q -= upper * (1.0 / diagonal(i, j, k));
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
