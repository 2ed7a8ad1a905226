// SPDX-License-Identifier: MIT
// Implicit residual smoothing (Jameson and Baker): the residual R is replaced by the solution of
//
//   (1 - eps delta_i^2)(1 - eps delta_j^2)(1 - eps delta_k^2) R_bar = R,
//
// one tridiagonal solve per grid line and direction, which lets the RK scheme run at about
// sqrt(1 + 4 eps) times its unsmoothed CFL limit. The coefficients are constant, so each line
// length's elimination factors are computed once; the j lines close on themselves around the O
// (a cyclic system, Sherman-Morrison). Beyond the ends of an open line R_bar is taken as zero.
#pragma once

#include <vector>

#include "core/array3.hpp"
#include "core/state.hpp"

namespace rollsim::time {

// The factors of one line's constant-coefficient system.
class LineSolver {
 public:
  LineSolver() = default;
  LineSolver(int n, double eps, bool cyclic);

  int n() const { return static_cast<int>(inv_pivot_.size()); }

  // Solves in place for values v[0], v[stride], ... applied to `width` consecutive lines.
  void solve(Cons* v, std::ptrdiff_t stride, int width) const;

 private:
  void eliminate(Cons* v, std::ptrdiff_t stride, int width) const;

  double eps_ = 0.0;
  bool cyclic_ = false;
  std::vector<double> inv_pivot_;  // 1 / m_t of the forward elimination
  std::vector<double> upper_;      // c'_t
  std::vector<double> z_;          // the Sherman-Morrison correction vector (cyclic only)
  double gamma_ = 0.0;
  double z_factor_ = 0.0;  // 1 + z_0 + beta z_{n-1} / gamma
};

class ResidualSmoother {
 public:
  ResidualSmoother() = default;
  ResidualSmoother(int ni, int nj, int nk, double eps, bool periodic_j);

  bool active() const { return eps_ > 0.0; }
  void apply(Array3<Cons>& R) const;

 private:
  double eps_ = 0.0;
  LineSolver i_, j_, k_;
};

// eps = ((cfl / cfl_unsmoothed)^2 - 1) / 4, or 0 below cfl_unsmoothed: the smallest
// coefficient for which the smoothed scheme is stable at this CFL number.
double smoothing_for_cfl(double cfl);

}  // namespace rollsim::time
