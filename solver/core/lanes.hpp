// SPDX-License-Identifier: MIT
// Four doubles in one vector (GCC's vector extension), for kernels that run on four cells at once.
// Each operation acts lane by lane with the scalar instruction's IEEE rounding (the build turns
// off fused multiply-adds, -ffp-contract=off), so a lane gives the bits the same arithmetic on
// doubles gives.
#pragma once

#include <immintrin.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>

#include "core/vec3.hpp"

namespace rollsim {

inline constexpr int kLanes = 4;
using Lanes = double __attribute__((vector_size(kLanes * sizeof(double))));
using LaneBits = std::uint64_t __attribute__((vector_size(kLanes * sizeof(double))));

inline Lanes broadcast(double x) { return Lanes{x, x, x, x}; }

// The correctly rounded square root, as std::sqrt.
inline Lanes square_root(Lanes x) {
#if defined(__AVX__)
  return _mm256_sqrt_pd(x);
#else
  return Lanes{std::sqrt(x[0]), std::sqrt(x[1]), std::sqrt(x[2]), std::sqrt(x[3])};
#endif
}

// |x| by its sign bit, as std::abs: -0 gives +0.
inline Lanes magnitude(Lanes x) {
  constexpr std::uint64_t kAllButSign = ~(std::uint64_t{1} << 63);
  return std::bit_cast<Lanes>(std::bit_cast<LaneBits>(x) & kAllButSign);
}

// std::max's rule, a < b ? b : a, lane by lane.
inline Lanes larger(Lanes a, Lanes b) { return a < b ? b : a; }

// Three components of four cells or faces.
struct Vec3Lanes {
  Lanes c[3];
  Lanes operator[](int d) const { return c[d]; }
};

inline Vec3Lanes operator+(const Vec3Lanes& a, const Vec3Lanes& b) {
  return {{a[0] + b[0], a[1] + b[1], a[2] + b[2]}};
}
inline Vec3Lanes operator-(const Vec3Lanes& a, const Vec3Lanes& b) {
  return {{a[0] - b[0], a[1] - b[1], a[2] - b[2]}};
}

// a . b and a x b in the orders of Eigen's Vec3::dot and Vec3::cross.
inline Lanes dot(const Vec3Lanes& a, const Vec3Lanes& b) {
  return (a[0] * b[0] + a[1] * b[1]) + a[2] * b[2];
}
inline Vec3Lanes cross(const Vec3Lanes& a, const Vec3Lanes& b) {
  return {{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
}

// The indices of the lanes of the group of `count` items that starts at `first`: first + l,
// the last item repeated in the lanes past the end (whose results are not stored).
inline std::array<int, kLanes> lane_indices(int first, int count) {
  std::array<int, kLanes> n;
  for (int l = 0; l < kLanes; ++l) n[l] = std::min(first + l, count - 1);
  return n;
}

}  // namespace rollsim
