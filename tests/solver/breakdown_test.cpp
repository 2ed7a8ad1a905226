// SPDX-License-Identifier: MIT
// Breakdown detection on a manufactured field laid onto the `paper` grid: over each side a conical
// vortex of the Batchelor type (a Gaussian axial excess on the axis, a swirl that vanishes on it)
// whose axial velocity falls linearly from a jet of 1.5 |U_inf| through |U_inf| and through zero
// at known x, whose core total-pressure loss jumps at a known x while its radius grows by half,
// so that each criterion has its own exact answer.
#include "flow/breakdown.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "bc/boundaries.hpp"
#include "case/case.hpp"
#include "flow/flow_level.hpp"
#include "flow/free_stream.hpp"
#include "flow/vortex_fields.hpp"
#include "flux/scheme.hpp"
#include "grid/c_o_grid.hpp"
#include "grid/grid_spec.hpp"

namespace rollsim::flow {
namespace {

constexpr double kJet = 1.5;         // u_c / |U_inf| ahead of x_jet
constexpr double kJetEnd = 0.3;      // the axial velocity falls linearly from here ...
constexpr double kReversed = -0.3;   // ... to this, and stays
constexpr double kJumpWidth = 0.03;  // of the tanh jump of the loss and the radius
constexpr double kSwirl = 2.33;      // v_theta = kSwirl |U_inf| (r / r0) exp(-r^2 / r0^2)

struct SideVortex {
  double sign = -1.0;          // -1 port, +1 starboard: y of the axis, and the sense of its swirl
  double reversal_x = 0;       // where the axial velocity on the axis is zero; 0: no vortex
  double jump_x = 2.0;         // where the core loss jumps (beyond the wing: none)
  double radius_growth = 0.5;  // of the core radius across the jump

  double core_velocity(double x) const {
    const double u = kJet - kJet * (x - kJetEnd) / (reversal_x - kJetEnd);
    return std::clamp(u, kReversed, kJet);
  }
  // The x where the core velocity falls to u (between kJet and kReversed).
  double x_at_core_velocity(double u) const {
    return kJetEnd + (kJet - u) / kJet * (reversal_x - kJetEnd);
  }
  Vec3 axis() const { return Vec3(1.0, sign * 0.28, 0.14).normalized(); }
};

double step(double x, double at) { return 0.5 * (1.0 + std::tanh((x - at) / kJumpWidth)); }

// rho = 1; p such that p0 = p0_inf (1 - loss) at the local Mach number, on the subsonic branch of
// p (1 + a / p)^e, a = (gamma - 1) / 2 |V|^2 / gamma, which rises from its least value at the
// sonic p = (e - 1) a.
Prim state_with_loss(const Vec3& v, double loss, const Prim& inf, const Gas& gas) {
  const double p0 = total_pressure(inf, gas) * (1.0 - loss);
  const double e = gas.gamma / (gas.gamma - 1.0);
  const double a = 0.5 * (gas.gamma - 1.0) * v.squaredNorm() / gas.gamma;
  double low = (e - 1.0) * a;
  double high = p0;
  for (int n = 0; n < 60; ++n) {
    const double p = 0.5 * (low + high);
    (p * std::pow(1.0 + a / p, e) < p0 ? low : high) = p;
  }
  return Prim(1.0, v, 0.5 * (low + high));
}

Prim manufactured(const Vec3& P, const SideVortex (&sides)[2], const Prim& inf, const Gas& gas) {
  Vec3 v = inf.velocity();
  double loss = 0.0;
  for (const SideVortex& s : sides) {
    if (s.reversal_x == 0.0) continue;
    const Vec3 d = s.axis();
    const Vec3 foot = P.dot(d) * d;
    const Vec3 radial = P - foot;
    const double x = foot.x();
    const double r0 = 0.05 * std::max(x, 0.02) * (1.0 + s.radius_growth * step(x, s.jump_x));
    const double r = radial.norm();
    const double g = std::exp(-r * r / (r0 * r0));
    v += (s.core_velocity(x) - inf.velocity().dot(d)) * g * d;
    if (r > 0.0) v += s.sign * kSwirl * (r / r0) * g * d.cross(radial / r);
    loss += (0.05 + 0.25 * step(x, s.jump_x)) * g;
  }
  return state_with_loss(v, loss, inf, gas);
}

FlowLevel lay_field(const SideVortex (&sides)[2]) {
  const grid::CoGrid g = grid::generate_c_o_grid(grid::grid_preset("paper"));
  const Gas gas;
  const Prim inf = free_stream_state(0.5, 17.0, 0.0, gas);
  NumericsSettings numerics;
  FlowLevel L = make_flow_level(grid::make_block(g.topology, g.nodes),
                                bc::c_o_boundaries(),
                                flux::make_scheme(numerics, 0),
                                gas,
                                inf);
  const grid::Block& b = L.block;
  Array3<Cons> cells(b.ci(), b.cj(), b.ck(), Cons());
  for (int k = 0; k < b.ck(); ++k) {
    for (int j = 0; j < b.cj(); ++j) {
      for (int i = 0; i < b.ci(); ++i) {
        cells(i, j, k) = to_cons(manufactured(b.cell_centre(i, j, k), sides, inf, gas), gas);
      }
    }
  }
  set_interior_state(L, cells, "manufactured field");
  return L;
}

VortexBreakdown detect(const FlowLevel& L) {
  return detect_breakdown(L.block, L.W, L.free_stream, L.gas);
}

// The streamwise spacing of the core's stations around x.
double spacing_at(const SideBreakdown& side, double x) {
  for (std::size_t n = 0; n + 1 < side.core.size(); ++n) {
    if (side.core[n + 1].x >= x) return side.core[n + 1].x - side.core[n].x;
  }
  return 0.0;
}

void expect_within_a_cell(const SideBreakdown& side,
                          const std::optional<double>& found,
                          double expected,
                          const char* what) {
  ASSERT_TRUE(found.has_value()) << what << " found no breakdown";
  const double h = spacing_at(side, expected);
  EXPECT_GT(h, 0.0);
  EXPECT_NEAR(*found, expected, h) << what;
}

// The |H_n| = 1/2 point of the axis: there the velocity is the core velocity along the axis
// plus the free stream's part across it, and the vorticity lies along the axis.
double helicity_x(const SideVortex& s, const Prim& inf) {
  const Vec3 d = s.axis();
  const double across = (inf.velocity() - inf.velocity().dot(d) * d).norm();
  return s.x_at_core_velocity(across / std::sqrt(3.0));
}

TEST(Breakdown, EachCriterionFindsItsPositionOnAManufacturedVortexWithinOneCell) {
  const SideVortex port{-1.0, 0.7, 0.6};
  const SideVortex starboard{+1.0, 0.85, 0.65};
  const SideVortex sides[2] = {port, starboard};
  const FlowLevel L = lay_field(sides);
  const VortexBreakdown b = detect(L);
  const std::pair<const SideBreakdown*, const SideVortex*> checks[] = {{&b.port, &port},
                                                                       {&b.starboard, &starboard}};
  for (const auto& [found, field] : checks) {
    ASSERT_GT(found->core.size(), 30u);
    expect_within_a_cell(
        *found, found->criteria.reversed_flow_x, field->reversal_x, "reversed flow");
    expect_within_a_cell(
        *found, found->criteria.deceleration_x, field->x_at_core_velocity(1.0), "deceleration");
    expect_within_a_cell(*found, found->criteria.total_pressure_x, field->jump_x, "total pressure");
    expect_within_a_cell(
        *found, found->criteria.helicity_x, helicity_x(*field, L.free_stream), "helicity");
    // The core line follows the axis: its centres lie within a third of the core radius (about
    // half a cell: the j and k lines are skewed to the core), and its
    // direction, a chord of two stations, within what that scatter allows.
    for (const CoreSample& c : found->core) {
      const Vec3 d = field->axis();
      const double off_axis = (c.position - c.position.dot(d) * d).norm();
      EXPECT_LT(off_axis, 0.05 * c.x / 3.0) << "x " << c.x;
      EXPECT_GT(c.direction.dot(d), 0.9) << "x " << c.x;
    }
  }
}

TEST(Breakdown, MirroringTheFieldMirrorsTheResult) {
  const SideVortex sides[2] = {{-1.0, 0.7, 0.6}, {+1.0, 0.0, 2.0}};
  const SideVortex mirrored[2] = {{-1.0, 0.0, 2.0}, {+1.0, 0.7, 0.6}};
  const VortexBreakdown a = detect(lay_field(sides));
  const VortexBreakdown m = detect(lay_field(mirrored));
  EXPECT_TRUE(a.starboard.core.empty());
  EXPECT_TRUE(m.port.core.empty());
  const auto same = [](const std::optional<double>& x, const std::optional<double>& y) {
    ASSERT_EQ(x.has_value(), y.has_value());
    if (x) {
      EXPECT_NEAR(*x, *y, 1e-9);
    }
  };
  ASSERT_TRUE(a.port.criteria.reversed_flow_x.has_value());
  same(a.port.criteria.reversed_flow_x, m.starboard.criteria.reversed_flow_x);
  same(a.port.criteria.deceleration_x, m.starboard.criteria.deceleration_x);
  same(a.port.criteria.total_pressure_x, m.starboard.criteria.total_pressure_x);
  same(a.port.criteria.helicity_x, m.starboard.criteria.helicity_x);
  ASSERT_EQ(a.port.core.size(), m.starboard.core.size());
  for (std::size_t n = 0; n < a.port.core.size(); ++n) {
    const CoreSample& p = a.port.core[n];
    const CoreSample& s = m.starboard.core[n];
    EXPECT_NEAR(p.position.y(), -s.position.y(), 1e-9);
    EXPECT_NEAR(p.axial_velocity, s.axial_velocity, 1e-9);
    EXPECT_NEAR(p.radius, s.radius, 1e-9);
  }
}

TEST(Breakdown, AnIntactVortexHasNoBreakdownAndAUniformStreamNoCore) {
  // Reversal and jump beyond the trailing edge: a jet-like core all along the wing.
  const SideVortex intact[2] = {{-1.0, 5.0, 2.0}, {+1.0, 5.0, 2.0}};
  const VortexBreakdown a = detect(lay_field(intact));
  for (const SideBreakdown* s : {&a.port, &a.starboard}) {
    EXPECT_GT(s->core.size(), 30u);
    EXPECT_EQ(s->criteria, BreakdownCriteria{}) << "no criterion is met";
  }
  // A loss that jumps in a core that does not grow is not breakdown by (c).
  const SideVortex tight[2] = {{-1.0, 5.0, 0.6, 0.0}, {+1.0, 5.0, 0.6, 0.0}};
  const VortexBreakdown t = detect(lay_field(tight));
  EXPECT_FALSE(t.port.criteria.total_pressure_x.has_value());
  EXPECT_FALSE(t.starboard.criteria.total_pressure_x.has_value());
  const SideVortex none[2] = {{-1.0, 0.0, 2.0}, {+1.0, 0.0, 2.0}};
  const VortexBreakdown u = detect(lay_field(none));
  for (const SideBreakdown* s : {&u.port, &u.starboard}) {
    EXPECT_TRUE(s->core.empty());
    EXPECT_EQ(s->criteria, BreakdownCriteria{}) << "no criterion is met";
  }
}

TEST(VortexFields, VorticityVanishesInAUniformStreamAndIsTwiceTheRotationRateInASolidBodyTurn) {
  const SideVortex none[2] = {{-1.0, 0.0, 2.0}, {+1.0, 0.0, 2.0}};
  FlowLevel L = lay_field(none);
  VortexFields f = vortex_fields(L.block, L.W, L.free_stream, L.gas);
  double largest = 0.0;
  for (const Vec3& w : f.vorticity) largest = std::max(largest, w.norm());
  EXPECT_LT(largest, 1e-6);  // against some 100 in the cores of the manufactured vortex
  // Rotation about x at rate 0.3 (the ghost cells keep the free stream: look inside).
  const grid::Block& b = L.block;
  Array3<Cons> cells(b.ci(), b.cj(), b.ck(), Cons());
  for (int k = 0; k < b.ck(); ++k) {
    for (int j = 0; j < b.cj(); ++j) {
      for (int i = 0; i < b.ci(); ++i) {
        const Vec3 P = b.cell_centre(i, j, k);
        const Vec3 v = L.free_stream.velocity() + 0.3 * Vec3::UnitX().cross(P);
        cells(i, j, k) = to_cons(Prim(1.0, v, L.free_stream.p()), L.gas);
      }
    }
  }
  set_interior_state(L, cells, "solid-body turn");
  f = vortex_fields(L.block, L.W, L.free_stream, L.gas);
  const Vec3 w = f.vorticity(b.ci() / 2, b.cj() / 2, b.ck() / 4);
  // The face velocity is the mean of two cell centres' values, not the face centre's: exact to
  // the grid's stretching only.
  EXPECT_NEAR(w.x(), 0.6, 0.03);
  EXPECT_NEAR(w.y(), 0.0, 0.03);
  EXPECT_NEAR(w.z(), 0.0, 0.03);
}

}  // namespace
}  // namespace rollsim::flow
