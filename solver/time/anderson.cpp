// SPDX-License-Identifier: MIT
#include "time/anderson.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <stdexcept>

#include "core/parallel.hpp"

namespace rollsim::time {
namespace {

constexpr Eigen::Index kChunk = 4096;

Eigen::Index chunks_of(Eigen::Index n) { return (n + kChunk - 1) / kChunk; }

// body(c, begin, end) over the chunks of [0, n), shared among threads when worth it.
template <class Body>
void for_each_chunk(Eigen::Index n, Body&& body) {
  const Eigen::Index chunks = chunks_of(n);
#pragma omp parallel for if (worth_threads(static_cast <std::size_t>(n)))
  for (Eigen::Index c = 0; c < chunks; ++c) {
    const Eigen::Index begin = c * kChunk;
    body(c, begin, std::min(n, begin + kChunk));
  }
}

}  // namespace

AndersonMixing::AndersonMixing(int depth)
    : depth_(depth),
      dF_(static_cast<std::size_t>(std::max(depth, 0))),
      dG_(static_cast<std::size_t>(std::max(depth, 0))) {
  if (depth < 1) throw std::invalid_argument("Anderson mixing: the depth must be at least 1");
  gram_.setZero(depth, depth);
  projection_.setZero(depth);
}

void AndersonMixing::reset() {
  stored_ = 0;
  newest_ = -1;
  started_ = false;
  gamma_.resize(0);
}

void AndersonMixing::mix(const Eigen::VectorXd& x, Eigen::VectorXd& g) {
  const Eigen::Index n = g.size();
  if (x.size() != n) throw std::invalid_argument("Anderson mixing: x and g differ in size");
  const bool threads = worth_threads(static_cast<std::size_t>(n));
  if (!started_) {
    f_last_.resize(n);
    g_last_.resize(n);
    double* f_last = f_last_.data();
    double* g_last = g_last_.data();
#pragma omp parallel for if (threads)
    for (Eigen::Index i = 0; i < n; ++i) {
      f_last[i] = g[i] - x[i];
      g_last[i] = g[i];
    }
    started_ = true;
    gamma_.resize(0);
    return;
  }
  newest_ = (newest_ + 1) % depth_;
  stored_ = std::min(stored_ + 1, depth_);
  const auto slot = static_cast<std::size_t>(newest_);
  dF_[slot].resize(n);
  dG_[slot].resize(n);
  {
    double* dF = dF_[slot].data();
    double* dG = dG_[slot].data();
    double* f_last = f_last_.data();
    double* g_last = g_last_.data();
#pragma omp parallel for if (threads)
    for (Eigen::Index i = 0; i < n; ++i) {
      const double f = g[i] - x[i];
      dF[i] = f - f_last[i];
      dG[i] = g[i] - g_last[i];
      f_last[i] = f;
      g_last[i] = g[i];
    }
  }
  // The Gram row of the new difference and its projection on the new residual, chunk by chunk.
  const int m = stored_;
  const Eigen::Index chunks = chunks_of(n);
  Eigen::MatrixXd partial(m + 1, chunks);
  const double* dF_new = dF_[slot].data();
  const double* f_new = f_last_.data();
  for_each_chunk(n, [&](Eigen::Index c, Eigen::Index begin, Eigen::Index end) {
    for (int a = 0; a < m; ++a) {
      const double* other = dF_[static_cast<std::size_t>(a)].data();
      double s = 0.0;
      for (Eigen::Index i = begin; i < end; ++i) s += dF_new[i] * other[i];
      partial(a, c) = s;
    }
    double s = 0.0;
    for (Eigen::Index i = begin; i < end; ++i) s += dF_new[i] * f_new[i];
    partial(m, c) = s;
  });
  for (int a = 0; a <= m; ++a) {
    double s = 0.0;
    for (Eigen::Index c = 0; c < chunks; ++c) s += partial(a, c);
    if (a < m) {
      gram_(newest_, a) = gram_(a, newest_) = s;
    } else {
      // dF_a . f_k = dF_a . f_{k-1} + dF_a . dF_new for the older differences.
      for (int b = 0; b < m; ++b) {
        if (b != newest_) projection_[b] += gram_(b, newest_);
      }
      projection_[newest_] = s;
    }
  }
  // The normal equations, solved by a rank-revealing factorisation: two nearly parallel
  // differences (a converged mode) must not blow the coefficients up.
  gamma_ = gram_.topLeftCorner(m, m).completeOrthogonalDecomposition().solve(projection_.head(m));
  for_each_chunk(n, [&](Eigen::Index, Eigen::Index begin, Eigen::Index end) {
    for (int a = 0; a < m; ++a) {
      const double* dG = dG_[static_cast<std::size_t>(a)].data();
      const double w = gamma_[a];
      for (Eigen::Index i = begin; i < end; ++i) g[i] -= w * dG[i];
    }
  });
}

}  // namespace rollsim::time
