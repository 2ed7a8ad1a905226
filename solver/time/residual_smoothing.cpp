// SPDX-License-Identifier: MIT
#include "time/residual_smoothing.hpp"

#include <algorithm>
#include <stdexcept>

#include "core/parallel.hpp"

namespace rollsim::time {
namespace {

// The unsmoothed stability limit of the 5-stage scheme with the 3-D sum of spectral radii, as
// measured on the delta-wing grids (free-stream perturbations grow above it).
constexpr double kUnsmoothedCfl = 2.3;

}  // namespace

double smoothing_for_cfl(double cfl) {
  const double r = cfl / kUnsmoothedCfl;
  return r <= 1.0 ? 0.0 : 0.25 * (r * r - 1.0);
}

LineSolver::LineSolver(int n, double eps, bool cyclic) : eps_(eps), cyclic_(cyclic && n > 2) {
  if (n < 1) throw std::invalid_argument("LineSolver: empty line");
  const double a = -eps;  // sub- and super-diagonal
  std::vector<double> diag(n, 1.0 + 2.0 * eps);
  if (cyclic_) {
    // Sherman-Morrison: the corners (both a) move into a rank-one term u v^T with
    // u = (gamma, 0, ..., 0, a), v = (1, 0, ..., 0, a / gamma).
    gamma_ = -diag[0];
    diag[0] -= gamma_;
    diag[n - 1] -= a * a / gamma_;
  }
  inv_pivot_.resize(n);
  upper_.resize(n);
  double prev_upper = 0.0;
  for (int t = 0; t < n; ++t) {
    const double m = diag[t] - (t > 0 ? a * prev_upper : 0.0);
    inv_pivot_[t] = 1.0 / m;
    upper_[t] = a / m;
    prev_upper = upper_[t];
  }
  if (cyclic_) {
    z_.assign(n, 0.0);
    z_[0] = gamma_;
    z_[n - 1] = a;
    // Eliminate the scalar system for z, as eliminate() does for Cons.
    for (int t = 0; t < n; ++t) z_[t] = (z_[t] - (t > 0 ? a * z_[t - 1] : 0.0)) * inv_pivot_[t];
    for (int t = n - 2; t >= 0; --t) z_[t] -= upper_[t] * z_[t + 1];
    z_factor_ = 1.0 + z_[0] + a * z_[n - 1] / gamma_;
  }
}

void LineSolver::eliminate(Cons* v, std::ptrdiff_t stride, int width) const {
  const int n = this->n();
  const double a = -eps_;
  for (int w = 0; w < width; ++w) v[w].q *= inv_pivot_[0];
  for (int t = 1; t < n; ++t) {
    Cons* row = v + t * stride;
    const Cons* prev = row - stride;
    for (int w = 0; w < width; ++w) row[w].q = (row[w].q - a * prev[w].q) * inv_pivot_[t];
  }
  for (int t = n - 2; t >= 0; --t) {
    Cons* row = v + t * stride;
    const Cons* next = row + stride;
    for (int w = 0; w < width; ++w) row[w].q -= upper_[t] * next[w].q;
  }
}

void LineSolver::solve(Cons* v, std::ptrdiff_t stride, int width) const {
  eliminate(v, stride, width);
  if (!cyclic_) return;
  const int n = this->n();
  const double a = -eps_;
  const Cons* last = v + (n - 1) * stride;
  for (int w = 0; w < width; ++w) {
    const Vec5 fact = (v[w].q + (a / gamma_) * last[w].q) / z_factor_;
    for (int t = 0; t < n; ++t) v[t * stride + w].q -= z_[t] * fact;
  }
}

ResidualSmoother::ResidualSmoother(int ni, int nj, int nk, double eps, bool periodic_j)
    : eps_(eps) {
  if (eps <= 0.0) return;
  i_ = LineSolver(ni, eps, false);
  j_ = LineSolver(nj, eps, periodic_j);
  k_ = LineSolver(nk, eps, false);
}

void ResidualSmoother::apply(Array3<Cons>& R) const {
  if (!active()) return;
  const int ni = R.ni();
  const int nj = R.nj();
  const int nk = R.nk();
  const std::ptrdiff_t sj = ni;
  const std::ptrdiff_t sk = static_cast<std::ptrdiff_t>(ni) * nj;
  // i lines one by one; j and k lines a whole row of i at a time (contiguous in memory).
#pragma omp parallel for if (worth_threads(R.size()))
  for (int k = 0; k < nk; ++k) {
    for (int j = 0; j < nj; ++j) i_.solve(&R(0, j, k), 1, 1);
    j_.solve(&R(0, 0, k), sj, ni);
  }
#pragma omp parallel for if (worth_threads(R.size()))
  for (int j = 0; j < nj; ++j) k_.solve(&R(0, j, 0), sk, ni);
}

}  // namespace rollsim::time
