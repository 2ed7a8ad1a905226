// SPDX-License-Identifier: MIT
#include "time/dual_time.hpp"

#include "core/parallel.hpp"

namespace rollsim::time {
namespace {

Array3<double> face_speeds(const BackwardDifference& bdf,
                           double dtau,
                           const Array3<double>& swept_new,
                           const Array3<double>& swept_now) {
  Array3<double> g = swept_new;
  const bool second = bdf.c_prev != 0.0;
  const std::size_t n = g.size();
  double* out = g.data();
  const double* now = swept_now.data();
#pragma omp parallel for if (worth_threads(n))
  for (std::size_t f = 0; f < n; ++f) {
    out[f] = (bdf.c_new * out[f] - (second ? bdf.c_prev * now[f] : 0.0)) / dtau;
  }
  return g;
}

}  // namespace

Array3<Cons> physical_source(const BackwardDifference& bdf,
                             double dtau,
                             const Array3<double>& volume_now,
                             const Array3<Cons>& U_now,
                             const Array3<double>& volume_prev,
                             const Array3<Cons>& U_prev) {
  Array3<Cons> s(U_now.ni(), U_now.nj(), U_now.nk(), Cons());
  const bool second = bdf.c_prev != 0.0;
  const std::size_t n = s.size();
#pragma omp parallel for if (worth_threads(n))
  for (std::size_t c = 0; c < n; ++c) {
    Vec5 q = (bdf.c_now * volume_now.data()[c]) * U_now.data()[c].q;
    if (second) q += (bdf.c_prev * volume_prev.data()[c]) * U_prev.data()[c].q;
    s.data()[c].q = q / dtau;
  }
  return s;
}

grid::FaceScalars gcl_face_speeds(const BackwardDifference& bdf,
                                  double dtau,
                                  const grid::FaceScalars& swept_new,
                                  const grid::FaceScalars& swept_now) {
  return {face_speeds(bdf, dtau, swept_new.i, swept_now.i),
          face_speeds(bdf, dtau, swept_new.j, swept_now.j),
          face_speeds(bdf, dtau, swept_new.k, swept_now.k)};
}

}  // namespace rollsim::time
