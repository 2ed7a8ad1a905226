// SPDX-License-Identifier: MIT
#include "time/rk5.hpp"

#include <cmath>
#include <vector>

#include "flow/residual.hpp"

namespace rollsim::time {
namespace {

void refresh(flow::FlowLevel& L) {
  bc::update_primitives_and_ghosts(L.block, L.bc, L.free_stream, L.gas, L.U, L.W);
}

// Q <- Q - D + P, plus physical_rate V U + physical_source in dual time.
void combine(flow::FlowLevel& L) {
  const std::size_t n = L.Q.size();
  Cons* q = L.Q.data();
  const Cons* d = L.D.data();
  const Cons* p = L.forcing.data();
#pragma omp parallel for
  for (std::size_t c = 0; c < n; ++c) q[c].q += p[c].q - d[c].q;
  if (L.physical_rate == 0.0) return;
  const bool source = L.physical_source.size() == n;
#pragma omp parallel for
  for (int k = 0; k < L.block.ck(); ++k) {
    for (int j = 0; j < L.block.cj(); ++j) {
      for (int i = 0; i < L.block.ci(); ++i) {
        Vec5& r = L.Q(i, j, k).q;
        r += (L.physical_rate * L.block.metrics.volume(i, j, k)) * L.U(i, j, k).q;
        if (source) r += L.physical_source(i, j, k).q;
      }
    }
  }
}

void scale(Array3<Cons>& a, double s) {
  const std::size_t n = a.size();
  Cons* p = a.data();
#pragma omp parallel for
  for (std::size_t c = 0; c < n; ++c) p[c].q *= s;
}

}  // namespace

double rms_density_residual(const flow::FlowLevel& L) {
  const int ni = L.Q.ni();
  const int nj = L.Q.nj();
  const int nk = L.Q.nk();
  std::vector<double> plane(nk, 0.0);
#pragma omp parallel for
  for (int k = 0; k < nk; ++k) {
    double sum = 0.0;
    for (int j = 0; j < nj; ++j) {
      for (int i = 0; i < ni; ++i) {
        const double r = L.Q(i, j, k)[0] / L.block.metrics.volume(i, j, k);
        sum += r * r;
      }
    }
    plane[k] = sum;
  }
  double sum = 0.0;
  for (double s : plane) sum += s;
  return std::sqrt(sum / (static_cast<double>(ni) * nj * nk));
}

void full_residual(flow::FlowLevel& L, double cfl) {
  refresh(L);
  flow::update_time_step(L, cfl);
  flow::convective_residual(L);
  flow::dissipative_residual(L, L.D);
  combine(L);
}

double rk5_step(flow::FlowLevel& L, const ResidualSmoother& smoother, const PseudoTime& pt) {
  const int ni = L.block.ci();
  const int nj = L.block.cj();
  const int nk = L.block.ck();
#pragma omp parallel for
  for (int k = 0; k < nk; ++k) {
    for (int j = 0; j < nj; ++j) {
      for (int i = 0; i < ni; ++i) L.U0(i, j, k) = L.U(i, j, k);
    }
  }
  double residual = 0.0;
  for (int s = 0; s < 5; ++s) {
    refresh(L);
    if (s == 0) flow::update_time_step(L, pt.cfl);
    flow::convective_residual(L);
    const double beta = pt.rk.beta[s];
    if (s == 0) {
      flow::dissipative_residual(L, L.D);
    } else if (beta > 0.0) {
      // D <- beta D_new + (1 - beta) D, accumulated in place.
      scale(L.D, (1.0 - beta) / beta);
      flow::add_dissipative_residual(L, L.D);
      scale(L.D, beta);
    }
    combine(L);
    if (s == 0) residual = rms_density_residual(L);
    const double a = pt.rk.alpha[s];
    // The smoothing acts on the local increments dt / V R, not on R: cell volumes span many
    // orders of magnitude, and smoothing R would carry large cells' residuals into small ones.
#pragma omp parallel for
    for (int k = 0; k < nk; ++k) {
      for (int j = 0; j < nj; ++j) {
        for (int i = 0; i < ni; ++i) {
          const double dt_v = L.dt_over_volume(i, j, k);
          const double implicit =
              1.0 + a * L.physical_rate * dt_v * L.block.metrics.volume(i, j, k);
          L.Q(i, j, k).q *= dt_v / implicit;
        }
      }
    }
    smoother.apply(L.Q);
#pragma omp parallel for
    for (int k = 0; k < nk; ++k) {
      for (int j = 0; j < nj; ++j) {
        for (int i = 0; i < ni; ++i) L.U(i, j, k).q = L.U0(i, j, k).q - a * L.Q(i, j, k).q;
      }
    }
  }
  refresh(L);
  return residual;
}

}  // namespace rollsim::time
