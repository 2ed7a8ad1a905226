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
#include <cstring>

#include "core/vec3.hpp"

namespace rollsim {

inline constexpr int kLanes = 4;
using Lanes = double __attribute__((vector_size(kLanes * sizeof(double))));
using LaneBits = std::uint64_t __attribute__((vector_size(kLanes * sizeof(double))));

// What a comparison of Lanes gives: all bits set in the lanes where it holds, else zero.
using LaneMask = decltype(Lanes{} < Lanes{});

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

// Five components (a flow state or a flux) of four cells or faces.
struct Vec5Lanes {
  Lanes c[5];
  Lanes operator[](int v) const { return c[v]; }
};

// The five components of four records of five doubles each (r[l][v] for v = 0 .. 4), loaded as
// whole records and transposed: four loads and eight shuffles for the first four components,
// where gathering them one by one takes four loads and three inserts per component.
inline Vec5Lanes transpose_records(const double* r0,
                                   const double* r1,
                                   const double* r2,
                                   const double* r3) {
  const auto load = [](const double* p) {
    Lanes x;
    std::memcpy(&x, p, sizeof x);
    return x;
  };
  const Lanes a = load(r0);
  const Lanes b = load(r1);
  const Lanes c = load(r2);
  const Lanes d = load(r3);
  const Lanes ab_even = __builtin_shufflevector(a, b, 0, 4, 2, 6);  // a0 b0 a2 b2
  const Lanes ab_odd = __builtin_shufflevector(a, b, 1, 5, 3, 7);   // a1 b1 a3 b3
  const Lanes cd_even = __builtin_shufflevector(c, d, 0, 4, 2, 6);
  const Lanes cd_odd = __builtin_shufflevector(c, d, 1, 5, 3, 7);
  return {{__builtin_shufflevector(ab_even, cd_even, 0, 1, 4, 5),
           __builtin_shufflevector(ab_odd, cd_odd, 0, 1, 4, 5),
           __builtin_shufflevector(ab_even, cd_even, 2, 3, 6, 7),
           __builtin_shufflevector(ab_odd, cd_odd, 2, 3, 6, 7),
           Lanes{r0[4], r1[4], r2[4], r3[4]}}};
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
