// SPDX-License-Identifier: MIT
#include "grid/stretching.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rollsim::grid {
namespace {

// Solves sinh(y) / y = c (c > 1) or sin(y) / y = c (c < 1) for y > 0 by bisection: the
// functions are monotone on the bracket, so bisection is robust and exact to round-off.
double solve_stretching_parameter(double c) {
  const bool hyperbolic = c > 1.0;
  auto f = [hyperbolic, c](double y) { return (hyperbolic ? std::sinh(y) : std::sin(y)) / y - c; };
  double lo = 1e-12;
  double hi = hyperbolic ? 1.0 : 3.141592653589793 - 1e-12;
  if (hyperbolic) {
    while (f(hi) < 0.0) hi *= 2.0;
  }
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    if ((f(mid) < 0.0) == hyperbolic) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

void check_arguments(int cells, double spacing, const char* what) {
  if (cells < 1) throw std::invalid_argument("stretching: cells must be at least 1");
  if (!(spacing > 0.0 && spacing < 1.0)) {
    throw std::invalid_argument(std::string("stretching: ") + what + " spacing " +
                                std::to_string(spacing) + " is not in (0, 1)");
  }
}

}  // namespace

std::vector<double> two_sided_stretching(int cells, double first, double last) {
  check_arguments(cells, first, "first");
  check_arguments(cells, last, "last");
  // Slopes ds/dxi at the ends, relative to a uniform distribution.
  const double s0 = first * cells;
  const double s1 = last * cells;
  const double a = std::sqrt(s1 / s0);
  const double b = std::sqrt(s0 * s1);
  std::vector<double> s(cells + 1);
  for (int n = 0; n <= cells; ++n) {
    const double xi = static_cast<double>(n) / cells;
    double u;
    if (std::abs(b - 1.0) < 1e-3) {
      // Vinokur's series for B close to 1.
      u = xi * (1.0 + 2.0 * (b - 1.0) * (xi - 0.5) * (1.0 - xi));
    } else if (b < 1.0) {
      const double dy = solve_stretching_parameter(1.0 / b);
      u = 0.5 * (1.0 + std::tanh(dy * (xi - 0.5)) / std::tanh(0.5 * dy));
    } else {
      const double dy = solve_stretching_parameter(1.0 / b);
      u = 0.5 * (1.0 + std::tan(dy * (xi - 0.5)) / std::tan(0.5 * dy));
    }
    s[n] = u / (a + (1.0 - a) * u);
  }
  s.front() = 0.0;
  s.back() = 1.0;
  return s;
}

std::vector<double> one_sided_stretching(int cells, double first) {
  check_arguments(cells, first, "first");
  const double s0 = first * cells;
  std::vector<double> s(cells + 1);
  for (int n = 0; n <= cells; ++n) {
    const double xi = static_cast<double>(n) / cells;
    if (std::abs(s0 - 1.0) < 1e-3) {
      s[n] = xi;
    } else if (s0 < 1.0) {
      const double dy = solve_stretching_parameter(1.0 / s0);
      s[n] = 1.0 + std::tanh(0.5 * dy * (xi - 1.0)) / std::tanh(0.5 * dy);
    } else {
      const double dy = solve_stretching_parameter(1.0 / s0);
      s[n] = 1.0 + std::tan(0.5 * dy * (xi - 1.0)) / std::tan(0.5 * dy);
    }
  }
  s.front() = 0.0;
  s.back() = 1.0;
  return s;
}

}  // namespace rollsim::grid
