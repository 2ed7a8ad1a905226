// SPDX-License-Identifier: MIT
#include "time/rk5.hpp"

#include <cmath>
#include <vector>

#include "core/parallel.hpp"
#include "flow/residual.hpp"
#include "flow/residual_sweep.hpp"

namespace rollsim::time {
namespace {

void refresh(flow::FlowLevel& L) {
  bc::update_primitives_and_ghosts(L.block, L.bc, L.free_stream, L.gas, L.U, L.W);
}

// R* = Q - D + P + physical_rate V U + physical_source of cell (i, j, k), from Q - D.
[[gnu::always_inline]] inline Vec5 unsteady_residual(
    const flow::FlowLevel& L, int i, int j, int k, const Vec5& q_minus_d) {
  Vec5 r = q_minus_d;
  if (!L.forcing.empty()) r += L.forcing(i, j, k).q;
  if (L.physical_rate != 0.0) {
    r += (L.physical_rate * L.block.metrics.volume(i, j, k)) * L.U(i, j, k).q;
    if (!L.physical_source.empty()) r += L.physical_source(i, j, k).q;
  }
  return r;
}

}  // namespace

double rms_of_planes(const flow::FlowLevel& L, const std::vector<double>& plane_sums) {
  double sum = 0.0;
  for (double s : plane_sums) sum += s;
  return std::sqrt(sum / (static_cast<double>(L.block.ci()) * L.block.cj() * L.block.ck()));
}

void full_residual(flow::FlowLevel& L, double cfl) {
  refresh(L);
  flow::update_time_step(L, cfl);
  flow::sweep_residual(L, {}, [&](int i, int j, int k, const Cons& q, const Cons& d) {
    L.Q(i, j, k).q = unsteady_residual(L, i, j, k, q.q - d.q);
  });
}

double residual_rms(flow::FlowLevel& L, double cfl) {
  full_residual(L, cfl);
  std::vector<double> plane_sums(L.block.ck(), 0.0);
#pragma omp parallel for if (worth_threads(L.Q.size()))
  for (int k = 0; k < L.block.ck(); ++k) {
    for (int j = 0; j < L.block.cj(); ++j) {
      for (int i = 0; i < L.block.ci(); ++i) {
        const double r = L.Q(i, j, k)[0] / L.block.metrics.volume(i, j, k);
        plane_sums[k] += r * r;
      }
    }
  }
  return rms_of_planes(L, plane_sums);
}

double rk5_step(flow::FlowLevel& L, const ResidualSmoother& smoother, const PseudoTime& pt) {
  const int ni = L.block.ci();
  const int nj = L.block.cj();
  const int nk = L.block.ck();
  std::vector<double> plane_sums(nk, 0.0);
  if (L.U0.empty()) {
    L.U0 = Array3<Cons>(ni, nj, nk, Cons());
    L.D = Array3<Cons>(ni, nj, nk, Cons());
  }
  refresh(L);  // U may have changed since the last step (a multigrid correction, a new level)
  for (int s = 0; s < 5; ++s) {
    if (s == 0) flow::update_time_step(L, pt.cfl);
    const double a = pt.rk.alpha[s];
    const double beta = pt.rk.beta[s];
    const bool dissipate = s == 0 || beta > 0.0;
    // One sweep per stage: the residual, D blended, the RMS of the first stage, and the local
    // increments dt / V R into Q (the first stage also keeps U^(0)). The smoothing acts on the
    // increments, not on R: cell volumes span many orders of magnitude, and smoothing R would
    // carry large cells' residuals into small ones.
    flow::sweep_residual(
        L, {true, dissipate}, [&](int i, int j, int k, const Cons& q, const Cons& d) {
          Vec5& blended = L.D(i, j, k).q;
          if (s == 0) {
            blended = d.q;
            L.U0(i, j, k) = L.U(i, j, k);
          } else if (dissipate) {
            blended = beta * d.q + (1.0 - beta) * blended;
          }
          const Vec5 r = unsteady_residual(L, i, j, k, q.q - blended);
          const double volume = L.block.metrics.volume(i, j, k);
          if (s == 0) plane_sums[k] += (r[0] / volume) * (r[0] / volume);
          const double dt_v = L.dt_over_volume(i, j, k);
          const double implicit = 1.0 + a * L.physical_rate * dt_v * volume;
          L.Q(i, j, k).q = r * (dt_v / implicit);
        });
    smoother.apply(L.Q);
#pragma omp parallel for if (worth_threads(L.Q.size()))
    for (int k = 0; k < nk; ++k) {
      for (int j = 0; j < nj; ++j) {
        for (int i = 0; i < ni; ++i) {
          Cons& u = L.U(i, j, k);
          u.q = L.U0(i, j, k).q - a * L.Q(i, j, k).q;
          L.W(i, j, k) = to_prim(u, L.gas);
        }
      }
    }
    bc::update_ghosts(L.block, L.bc, L.free_stream, L.gas, L.U, L.W);
  }
  return rms_of_planes(L, plane_sums);
}

}  // namespace rollsim::time
