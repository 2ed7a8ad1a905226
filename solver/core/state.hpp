// SPDX-License-Identifier: MIT
// Flow state of a perfect gas: conservative Cons = (rho, rho u, rho v, rho w, rho E) and
// primitive Prim = (rho, u, v, w, p), each five numbers with named accessors, the conversions
// between them, and the physical Euler flux through a (possibly moving) face with its
// differential (the flux Jacobian applied to an increment).
//
// Face convention used by every flux kernel: `area` is the face area vector S (|S| is the face
// area, its direction the face normal) and `grid_normal_speed` is the face's grid velocity
// dotted with S, x_t . S (not with the unit normal), so a flux is F(U) . S - (x_t . S) U.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <concepts>
#include <ostream>
#include <stdexcept>
#include <string>

#include "core/vec3.hpp"

namespace rollsim {

using Vec5 = Eigen::Matrix<double, 5, 1>;

struct Gas {
  double gamma = 1.4;  // ratio of specific heats c_p / c_v

  bool operator==(const Gas&) const = default;
};

// Throws std::invalid_argument naming the field and the problem.
inline void validate(const Gas& gas) {
  // NaN is caught on its own: an ordered comparison with it raises FE_INVALID under FP traps.
  if (std::isnan(gas.gamma)) throw std::invalid_argument("gas.gamma: is not a number");
  if (gas.gamma <= 1.0 || gas.gamma > 5.0 / 3.0) {
    throw std::invalid_argument("gas.gamma: " + std::to_string(gas.gamma) + " is not in (1, 5/3]");
  }
}

// Conservative variables; also the type of a flux (mass, momentum and energy flux).
struct Cons {
  Vec5 q = Vec5::Zero();  // (rho, rho u, rho v, rho w, rho E)

  Cons() = default;
  explicit Cons(const Vec5& values) : q(values) {}
  Cons(double rho, const Vec3& momentum, double rho_E) { q << rho, momentum, rho_E; }

  double rho() const { return q[0]; }
  Vec3 momentum() const { return q.segment<3>(1); }
  double rho_E() const { return q[4]; }
  Vec3 velocity() const { return momentum() / rho(); }
  double E() const { return q[4] / q[0]; }  // specific total energy

  double operator[](int v) const { return q[v]; }
  double& operator[](int v) { return q[v]; }
};

// Primitive variables.
struct Prim {
  Vec5 q = Vec5::Zero();  // (rho, u, v, w, p)

  Prim() = default;
  explicit Prim(const Vec5& values) : q(values) {}
  Prim(double rho, const Vec3& velocity, double p) { q << rho, velocity, p; }

  double rho() const { return q[0]; }
  Vec3 velocity() const { return q.segment<3>(1); }
  double u() const { return q[1]; }
  double v() const { return q[2]; }
  double w() const { return q[3]; }
  double p() const { return q[4]; }

  double operator[](int v) const { return q[v]; }
  double& operator[](int v) { return q[v]; }
};

// Linear algebra on a state: Cons with Cons and Prim with Prim, never mixed. Forced inline and
// written component by component: GCC otherwise keeps these, or the Eigen constructors inside
// them, as calls in the flux loops, where they cost a fifth of the time. The components are the
// same IEEE operations Eigen's expressions perform, so the results are the same bits.
template <class S>
concept FlowState = std::same_as<S, Cons> || std::same_as<S, Prim>;

template <FlowState S>
[[gnu::always_inline]] inline S operator+(const S& a, const S& b) {
  Vec5 r;
  for (int v = 0; v < 5; ++v) r[v] = a.q[v] + b.q[v];
  return S(r);
}
template <FlowState S>
[[gnu::always_inline]] inline S operator-(const S& a, const S& b) {
  Vec5 r;
  for (int v = 0; v < 5; ++v) r[v] = a.q[v] - b.q[v];
  return S(r);
}
template <FlowState S>
[[gnu::always_inline]] inline S operator-(const S& a) {
  Vec5 r;
  for (int v = 0; v < 5; ++v) r[v] = -a.q[v];
  return S(r);
}
template <FlowState S>
[[gnu::always_inline]] inline S operator*(double s, const S& a) {
  Vec5 r;
  for (int v = 0; v < 5; ++v) r[v] = s * a.q[v];
  return S(r);
}
template <FlowState S>
[[gnu::always_inline]] inline S operator*(const S& a, double s) {
  Vec5 r;
  for (int v = 0; v < 5; ++v) r[v] = a.q[v] * s;
  return S(r);
}
template <FlowState S>
[[gnu::always_inline]] inline S& operator+=(S& a, const S& b) {
  for (int v = 0; v < 5; ++v) a.q[v] += b.q[v];
  return a;
}
template <FlowState S>
[[gnu::always_inline]] inline S& operator-=(S& a, const S& b) {
  for (int v = 0; v < 5; ++v) a.q[v] -= b.q[v];
  return a;
}
template <FlowState S>
bool operator==(const S& a, const S& b) {
  return a.q == b.q;
}
template <FlowState S>
std::ostream& operator<<(std::ostream& os, const S& a) {
  return os << "(" << a.q[0] << ", " << a.q[1] << ", " << a.q[2] << ", " << a.q[3] << ", " << a.q[4]
            << ")";
}

// p = (gamma - 1) (rho E - rho |u|^2 / 2)
inline Prim to_prim(const Cons& u, const Gas& gas) {
  const double rho = u.rho();
  const Vec3 vel = u.momentum() * (1.0 / rho);  // one division, not three
  return Prim(rho, vel, (gas.gamma - 1.0) * (u.rho_E() - 0.5 * rho * vel.squaredNorm()));
}

// rho E = p / (gamma - 1) + rho |u|^2 / 2
inline Cons to_cons(const Prim& w, const Gas& gas) {
  const double rho = w.rho();
  const Vec3 vel = w.velocity();
  return Cons(rho, rho * vel, w.p() / (gas.gamma - 1.0) + 0.5 * rho * vel.squaredNorm());
}

// Whether a state is physical: positive density and pressure.
inline bool admissible(const Cons& u, const Gas& gas) {
  return u.rho() > 0.0 && to_prim(u, gas).p() > 0.0;
}

// c = sqrt(gamma p / rho)
inline double sound_speed(const Prim& w, const Gas& gas) {
  return std::sqrt(gas.gamma * w.p() / w.rho());
}

// H = E + p / rho = gamma / (gamma - 1) p / rho + |u|^2 / 2
inline double total_enthalpy(const Prim& w, const Gas& gas) {
  return gas.gamma / (gas.gamma - 1.0) * w.p() / w.rho() + 0.5 * w.velocity().squaredNorm();
}

// Convective spectral radius through the face: |u . S - x_t . S| + c |S|.
inline double spectral_radius(const Prim& w,
                              const Vec3& area,
                              double grid_normal_speed,
                              const Gas& gas) {
  return std::abs(w.velocity().dot(area) - grid_normal_speed) + sound_speed(w, gas) * area.norm();
}

// F(U) . S - (x_t . S) U with V = u . S and V_rel = V - x_t . S:
//   (rho V_rel, rho u V_rel + p S, rho E V_rel + p V).
inline Cons euler_flux(const Prim& w, const Vec3& area, double grid_normal_speed, const Gas& gas) {
  const double rho = w.rho();
  const double p = w.p();
  const Vec3 vel = w.velocity();
  const double V = vel.dot(area);
  const double V_rel = V - grid_normal_speed;
  const double rho_E = p / (gas.gamma - 1.0) + 0.5 * rho * vel.squaredNorm();
  return Cons(rho * V_rel, rho * V_rel * vel + p * area, rho_E * V_rel + p * V);
}

// A dU, with A = d(euler_flux)/dU the flux Jacobian through S at the state U (W its primitive
// form), from the differentials of V = u . S and p, without forming A:
//   rho dV = dm . S - V drho,   dp = (gamma - 1) (d(rho E) - u . dm + |u|^2 / 2 drho),
//   A dU = (rho dV + V_rel drho, V_rel dm + rho dV u + dp S,
//           V_rel d(rho E) + (rho E + p) dV + V dp).
// Its divisions do not involve dU, so a chain of dependent increments (LU-SGS's sweeps) runs
// through multiplications and additions only.
[[gnu::always_inline]] inline Vec5 euler_flux_differential(const Cons& u,
                                                           const Prim& w,
                                                           const Vec5& du,
                                                           const Vec3& area,
                                                           double grid_normal_speed,
                                                           const Gas& gas) {
  const double rho = w.rho();
  const double p = w.p();
  const Vec3 vel = w.velocity();
  const double V = vel.dot(area);
  const double V_rel = V - grid_normal_speed;
  const Vec3 dm = du.segment<3>(1);
  const double rho_dV = dm.dot(area) - V * du[0];
  const double dp = (gas.gamma - 1.0) * (du[4] - vel.dot(dm) + 0.5 * vel.squaredNorm() * du[0]);
  Vec5 dF;
  dF[0] = rho_dV + V_rel * du[0];
  for (int d = 0; d < 3; ++d) dF[1 + d] = (V_rel * dm[d] + rho_dV * vel[d]) + dp * area[d];
  dF[4] = V_rel * du[4] + ((u.rho_E() + p) / rho) * rho_dV + V * dp;
  return dF;
}

}  // namespace rollsim
