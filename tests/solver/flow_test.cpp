// SPDX-License-Identifier: MIT
// The flow solver on the delta-wing grid: free-stream preservation, conservation, symmetry.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <variant>

#include "bc/boundaries.hpp"
#include "flow/free_stream.hpp"
#include "flow/residual.hpp"
#include "flow/residual_sweep.hpp"
#include "flow/steady.hpp"
#include "grid/c_o_grid.hpp"
#include "grid/deformation.hpp"
#include "scheme_cases.hpp"
#include "time/lu_sgs.hpp"
#include "time/multigrid.hpp"
#include "time/rk5.hpp"
#include "uniform_flow.hpp"

namespace rollsim::flow {
namespace {

using rollsim::testing::kSchemesAndSmoothers;
using rollsim::testing::scheme_case_name;
using rollsim::testing::SchemeCase;

// The tiny grid with the elevons at +10 deg: skewed, stretched and deformed cells.
grid::Block deformed_tiny_block() {
  const grid::CoGrid g = grid::generate_c_o_grid(grid::grid_preset("tiny"));
  Array3<Vec3> nodes = g.nodes;
  grid::ElevonDeformation(g, grid::ElevonSpec{}).deform(10.0, nodes);
  return grid::make_block(g.topology, std::move(nodes));
}

// The characteristic far field: the outgoing Riemann invariant and the entropy and tangential
// velocity of the interior on outflow, the incoming invariant and the free stream's on inflow.
TEST(FarField, KeepsTheUpwindInvariants) {
  const Gas gas;
  const Prim w_inf = free_stream_state(0.5, 17.0, 0.0, gas);
  const Prim w_in(0.93, Vec3(0.52, 0.03, 0.21), 0.66);
  const double g1 = gas.gamma - 1.0;
  const auto entropy = [&](const Prim& w) { return w.p() / std::pow(w.rho(), gas.gamma); };
  for (const Vec3& S : {Vec3(0.7, 0.1, -0.2), Vec3(-0.6, 0.3, 0.4)}) {
    const Prim w = bc::far_field_state(w_in, w_inf, S, 0.0, gas);
    const Vec3 n = S.normalized();
    const auto invariant = [&](const Prim& v, double sign) {
      return v.velocity().dot(n) + sign * 2.0 * sound_speed(v, gas) / g1;
    };
    EXPECT_NEAR(invariant(w, +1), invariant(w_in, +1), 1e-14);
    EXPECT_NEAR(invariant(w, -1), invariant(w_inf, -1), 1e-14);
    const bool outflow = w.velocity().dot(n) > 0.0;
    const Prim& upwind = outflow ? w_in : w_inf;
    EXPECT_NEAR(entropy(w), entropy(upwind), 1e-13 * entropy(upwind));
    const Vec3 tangential = w.velocity() - w.velocity().dot(n) * n;
    const Vec3 expected = upwind.velocity() - upwind.velocity().dot(n) * n;
    EXPECT_LT((tangential - expected).norm(), 1e-14);
  }
  // The free stream itself is a fixed point.
  const Prim same = bc::far_field_state(w_inf, w_inf, Vec3(0.3, -0.8, 0.5), 0.1, gas);
  EXPECT_LT((same.q - w_inf.q).norm(), 1e-14);
}

// The multigrid of a scheme and smoother on the deformed tiny block, started from w.
time::Multigrid tiny_multigrid(const SchemeCase& scheme,
                               const bc::BlockBoundaries& bc,
                               const Prim& w) {
  NumericsSettings numerics;
  numerics.scheme = scheme.kind;
  numerics.smoother = scheme.smoother;
  FlowLevel fine =
      make_flow_level(deformed_tiny_block(), bc, flux::make_scheme(numerics, 0), Gas{}, w);
  return time::Multigrid(
      std::move(fine), numerics, time::MultigridOptions{}, time::PseudoTime{numerics.cfl, {}});
}

class FreeStream : public ::testing::TestWithParam<SchemeCase> {};

// A uniform flow is an exact solution of the discrete equations on any closed cells: with the
// wall replaced by free-stream ghosts, it must stay uniform through multigrid cycles, with the
// apex line, the O closure, the wake cut and the characteristic far field all active.
TEST_P(FreeStream, IsPreservedOnTheDeformedGrid) {
  const Gas gas;
  const Prim w_inf = free_stream_state(0.5, 17.0, 20.0, gas);
  bc::BlockBoundaries bc = bc::c_o_boundaries();
  bc.k_min = bc::Side::kFixed;
  time::Multigrid mg = tiny_multigrid(GetParam(), bc, w_inf);
  ASSERT_EQ(mg.levels(), 3);
  double residual = 0.0;
  for (int cycle = 0; cycle < 50; ++cycle) residual = mg.cycle();
  EXPECT_LT(residual, 1e-13);
  EXPECT_LT(max_deviation(mg.finest(), to_cons(w_inf, gas)), 1e-13);
}

INSTANTIATE_TEST_SUITE_P(Schemes, FreeStream, kSchemesAndSmoothers, scheme_case_name);

class FineResidual : public ::testing::TestWithParam<SchemeCase> {};

// The residual a dual-time step measures its start by is the one the next cycle returns: the
// same state, the same figure, to the bit.
TEST_P(FineResidual, IsTheResidualTheNextCycleReturns) {
  time::Multigrid mg =
      tiny_multigrid(GetParam(), bc::c_o_boundaries(), free_stream_state(0.5, 17.0, 0.0, Gas{}));
  for (int cycle = 0; cycle < 5; ++cycle) mg.cycle();
  const double residual = mg.fine_residual();
  EXPECT_GT(residual, 1e-6);  // the flow about the wall is far from converged
  EXPECT_EQ(mg.fine_residual(), residual);
  EXPECT_EQ(mg.cycle(), residual);
}

INSTANTIATE_TEST_SUITE_P(Schemes, FineResidual, kSchemesAndSmoothers, scheme_case_name);

// The fluxes of face t of line (a, b) in direction D from the one-face kernels, as the sweep
// took them face by face before it took them a row at a time in lanes: the central flux, or a
// wall's pressure flux, and the dissipation `dissipation(central)` off walls and collapsed faces.
template <int D, class DissipationFn>
sweep_detail::FaceFluxes one_face(
    const FlowLevel& L, int t, int a, int b, const DissipationFn& dissipation) {
  using namespace sweep_detail;
  FaceFluxes f;
  const Vec3& S = Axis<D>::face(L.block.metrics, t, a, b);
  if (S.isZero(0.0)) return f;
  const double g = Axis<D>::speed(L.block, t, a, b);
  if (is_wall<D>(L, t, a, b)) {
    const double p = bc::wall_pressure(L.block, L.bc, L.W, L.gas, a, b);
    f.convective = Cons(0.0, p * S, p * g);
    return f;
  }
  central_face<D>(L, t, a, b, S, g, f.convective);
  f.dissipative = dissipation(f.convective, S, g);
  return f;
}

// The JST dissipation of face t from jst_dissipation with face_phi and face_sensor.
template <int D>
sweep_detail::FaceFluxes one_face(const FlowLevel& L, const flux::Jst& s, int t, int a, int b) {
  using namespace sweep_detail;
  return one_face<D>(L, t, a, b, [&](const Cons&, const Vec3&, double) {
    return flux::jst_dissipation(s.coeffs,
                                 face_phi<D>(L, t, a, b),
                                 s.pressure_sensor ? face_sensor<D>(L, t, a, b) : 1.0,
                                 at<Field<Cons>, D>(L.U, t - 2, a, b),
                                 at<Field<Cons>, D>(L.U, t - 1, a, b),
                                 at<Field<Cons>, D>(L.U, t, a, b),
                                 at<Field<Cons>, D>(L.U, t + 1, a, b));
  });
}

// The upwind dissipation of face t: the central flux minus roe_flux of the two cells' states or
// of muscl_face_states.
template <int D>
sweep_detail::FaceFluxes one_face(const FlowLevel& L, const flux::Upwind& s, int t, int a, int b) {
  using namespace sweep_detail;
  return one_face<D>(L, t, a, b, [&](const Cons& central, const Vec3& S, double g) {
    const Prim& w_l = at<Field<Prim>, D>(L.W, t - 1, a, b);
    const Prim& w_r = at<Field<Prim>, D>(L.W, t, a, b);
    if (s.first_order) return central - flux::roe_flux(w_l, w_r, S, g, L.gas, s.roe);
    const auto [face_l, face_r] = flux::muscl_face_states(at<Field<Prim>, D>(L.W, t - 2, a, b),
                                                          w_l,
                                                          w_r,
                                                          at<Field<Prim>, D>(L.W, t + 1, a, b),
                                                          s.muscl);
    return central - flux::roe_flux(face_l, face_r, S, g, L.gas, s.roe);
  });
}

Array3<double> random_speeds(const Array3<Vec3>& faces, std::mt19937& rng) {
  std::uniform_real_distribution<double> fraction(-0.3, 0.3);
  Array3<double> speeds(faces.ni(), faces.nj(), faces.nk(), 0.0);
  for (std::size_t f = 0; f < faces.size(); ++f) {
    speeds.data()[f] = fraction(rng) * faces.data()[f].norm();
  }
  return speeds;
}

void move_faces_at_random(FlowLevel& L, std::mt19937& rng) {
  const grid::Metrics& m = L.block.metrics;
  L.block.face_speed = grid::FaceScalars{
      random_speeds(m.face_i, rng), random_speeds(m.face_j, rng), random_speeds(m.face_k, rng)};
}

// The cells of L whose convective and dissipative sums from the sweep (of the parts asked for)
// differ from those of the one-face kernels of `scheme` summed in the sweep's order; the slip
// walls among the faces are counted into `walls`.
template <class Scheme>
int cells_differing_from_one_face_sums(const FlowLevel& L,
                                       const Scheme& scheme,
                                       ResidualParts parts,
                                       int& walls) {
  const int ni = L.block.ci();
  const int nj = L.block.cj();
  const int nk = L.block.ck();
  Array3<Cons> Q(ni, nj, nk, Cons());
  Array3<Cons> D(ni, nj, nk, Cons());
  sweep_residual(L, parts, [&](int i, int j, int k, const Cons& q, const Cons& d) {
    Q(i, j, k) = q;
    D(i, j, k) = d;
  });
  const bool periodic = L.bc.j == bc::Side::kPeriodic;
  int differing = 0;
  walls = 0;
  for (int k = 0; k < nk; ++k) {
    for (int j = 0; j < nj; ++j) {
      for (int i = 0; i < ni; ++i) {
        const auto i0 = one_face<0>(L, scheme, i, j, k);
        const auto i1 = one_face<0>(L, scheme, i + 1, j, k);
        const auto j0 = one_face<1>(L, scheme, j, i, k);
        const auto j1 = one_face<1>(L, scheme, periodic && j == nj - 1 ? 0 : j + 1, i, k);
        const auto k0 = one_face<2>(L, scheme, k, i, j);
        const auto k1 = one_face<2>(L, scheme, k + 1, i, j);
        const Cons q = ((i1.convective - i0.convective) + (j1.convective - j0.convective)) +
                       (k1.convective - k0.convective);
        const Cons d = ((i1.dissipative - i0.dissipative) + (j1.dissipative - j0.dissipative)) +
                       (k1.dissipative - k0.dissipative);
        const bool same_q = !parts.convective || Q(i, j, k) == q;
        const bool same_d = !parts.dissipative || D(i, j, k) == d;
        differing += same_q && same_d ? 0 : 1;
        walls += k == 0 && sweep_detail::is_wall<2>(L, 0, i, j) ? 1 : 0;
      }
    }
  }
  return differing;
}

// The sweep takes its faces a row at a time, four in lanes: each cell's convective and
// dissipative sums have the bits of the one-face kernels summed in the sweep's order, in a
// developing flow on the deformed tiny grid (walls, the apex line's collapsed faces, the O
// closure, the wake cut), with the pressure sensor on and off (the finest and the coarse levels'
// JST), on fixed and on moving faces.
TEST(Sweep, RowsOfFacesInLanesGiveTheOneFaceKernelsBits) {
  time::Multigrid mg = tiny_multigrid(SchemeCase{"jst", SchemeKind::kJst},
                                      bc::c_o_boundaries(),
                                      free_stream_state(0.5, 17.0, 0.0, Gas{}));
  for (int cycle = 0; cycle < 5; ++cycle) mg.cycle();
  std::mt19937 rng(29);
  for (const bool moving : {false, true}) {
    for (const bool sensor : {true, false}) {
      SCOPED_TRACE(std::string(moving ? "moving" : "fixed") + (sensor ? ", sensor" : ", nu = 1"));
      FlowLevel L = mg.finest();
      if (moving) move_faces_at_random(L, rng);
      flux::Jst& scheme = std::get<flux::Jst>(L.scheme);
      scheme.pressure_sensor = sensor;
      update_time_step(L, 1.0);
      int walls = 0;
      EXPECT_EQ(cells_differing_from_one_face_sums(L, scheme, {}, walls), 0);
      EXPECT_GT(walls, 0);
    }
  }
}

// The same for Roe's flux of the MUSCL face states (the finest level) and of the cells' own
// states (first order, the coarse levels), with the central flux the convective part's or, when
// the sweep asks for the dissipation alone, the upwind row's own.
TEST(Sweep, RowsOfRoeMusclFacesInLanesGiveTheOneFaceKernelsBits) {
  time::Multigrid mg = tiny_multigrid(SchemeCase{"roe_muscl", SchemeKind::kRoeMuscl},
                                      bc::c_o_boundaries(),
                                      free_stream_state(0.5, 17.0, 0.0, Gas{}));
  for (int cycle = 0; cycle < 5; ++cycle) mg.cycle();
  std::mt19937 rng(31);
  for (const bool moving : {false, true}) {
    for (const bool first_order : {false, true}) {
      for (const bool convective : {true, false}) {
        SCOPED_TRACE(std::string(moving ? "moving" : "fixed") +
                     (first_order ? ", first order" : ", MUSCL") +
                     (convective ? ", both parts" : ", dissipation alone"));
        FlowLevel L = mg.finest();
        if (moving) move_faces_at_random(L, rng);
        flux::Upwind& scheme = std::get<flux::Upwind>(L.scheme);
        scheme.first_order = first_order;
        int walls = 0;
        EXPECT_EQ(cells_differing_from_one_face_sums(L, scheme, {convective, true}, walls), 0);
        EXPECT_GT(walls, 0);
      }
    }
  }
}

// One LU-SGS step as the sweeps took it cell by cell before they formed each row's terms off
// the chain along i in lanes: the same coupling, diagonal, order of the terms and update.
double cell_by_cell_lu_sgs_step(FlowLevel& L, const time::LuSgs& settings) {
  const int ni = L.block.ci();
  const int nj = L.block.cj();
  const int nk = L.block.ck();
  const grid::Block& g = L.block;
  const grid::Metrics& m = g.metrics;
  const double omega = settings.omega;
  const double rms = time::residual_rms(L, 1.0);
  const auto diagonal = [&](int i, int j, int k) {
    const double radii = 1.0 / L.dt_over_volume(i, j, k);
    return radii * (1.0 / settings.cfl + omega) + L.physical_rate * m.volume(i, j, k);
  };
  const auto neighbour = [&](int i, int j, int k, const Vec3& S, double speed) -> Vec5 {
    if (S.isZero(0.0)) return Vec5::Zero();
    const Prim& w = L.W(i, j, k);
    const Vec5& du = L.Q(i, j, k).q;
    const Vec5 dF = euler_flux_differential(L.U(i, j, k), w, du, S, speed, L.gas);
    const double radius = omega * spectral_radius(w, S, speed, L.gas);
    Vec5 c;
    for (int v = 0; v < 5; ++v) c[v] = 0.5 * (dF[v] - radius * du[v]);
    return c;
  };
  const bool periodic = L.bc.j == bc::Side::kPeriodic;
  const auto cut_partner = [&](int i, int j) {
    const bool cut = L.bc.k_min == bc::Side::kBody && g.topology.is_cut_face(i, j);
    return cut ? g.topology.cut_partner_cell_j(j) : -1;
  };
  for (int j = 0; j < nj; ++j) {
    for (int k = 0; k < nk; ++k) {
      for (int i = 0; i < ni; ++i) {
        Vec5 rhs = -L.Q(i, j, k).q;
        if (i > 0) rhs -= neighbour(i - 1, j, k, -m.face_i(i, j, k), -g.speed_i(i, j, k));
        if (j > 0) rhs -= neighbour(i, j - 1, k, -m.face_j(i, j, k), -g.speed_j(i, j, k));
        if (k > 0) rhs -= neighbour(i, j, k - 1, -m.face_k(i, j, k), -g.speed_k(i, j, k));
        if (periodic && j == nj - 1) {
          rhs -= neighbour(i, 0, k, m.face_j(i, nj, k), g.speed_j(i, nj, k));
        }
        if (k == 0) {
          const int p = cut_partner(i, j);
          if (p >= 0 && p < j) rhs -= neighbour(i, p, 0, -m.face_k(i, j, 0), -g.speed_k(i, j, 0));
        }
        L.Q(i, j, k).q = rhs * (1.0 / diagonal(i, j, k));
      }
    }
  }
  for (int j = nj - 1; j >= 0; --j) {
    for (int k = nk - 1; k >= 0; --k) {
      for (int i = ni - 1; i >= 0; --i) {
        Vec5 upper = Vec5::Zero();
        if (i < ni - 1) {
          upper += neighbour(i + 1, j, k, m.face_i(i + 1, j, k), g.speed_i(i + 1, j, k));
        }
        if (j < nj - 1) {
          upper += neighbour(i, j + 1, k, m.face_j(i, j + 1, k), g.speed_j(i, j + 1, k));
        }
        if (k < nk - 1) {
          upper += neighbour(i, j, k + 1, m.face_k(i, j, k + 1), g.speed_k(i, j, k + 1));
        }
        if (periodic && j == 0) {
          upper += neighbour(i, nj - 1, k, -m.face_j(i, 0, k), -g.speed_j(i, 0, k));
        }
        if (k == 0) {
          const int p = cut_partner(i, j);
          if (p > j) upper += neighbour(i, p, 0, -m.face_k(i, j, 0), -g.speed_k(i, j, 0));
        }
        L.Q(i, j, k).q -= upper * (1.0 / diagonal(i, j, k));
      }
    }
  }
  for (int k = 0; k < nk; ++k) {
    for (int j = 0; j < nj; ++j) {
      for (int i = 0; i < ni; ++i) {
        const Cons updated(Vec5(L.U(i, j, k).q + L.Q(i, j, k).q));
        if (admissible(updated, L.gas)) L.U(i, j, k) = updated;
      }
    }
  }
  bc::update_primitives_and_ghosts(L.block, L.bc, L.free_stream, L.gas, L.U, L.W);
  return rms;
}

// The LU-SGS sweeps form each row's couplings in j and k, across the O closure and the wake cut,
// the i neighbour's part of its coupling and the diagonal four cells at a time, and run only the
// recurrence along i cell by cell: every cell's increment and new state have the bits of the
// cell-by-cell sweeps, in a developing flow on the deformed tiny grid (walls, collapsed faces,
// the O closure, the wake cut), steady and in dual time, on fixed and on moving faces.
TEST(LuSgs, RowsInLanesGiveTheCellByCellSweepsBits) {
  time::Multigrid mg =
      tiny_multigrid(SchemeCase{"jst_lu_sgs", SchemeKind::kJst, SmootherKind::kLuSgs},
                     bc::c_o_boundaries(),
                     free_stream_state(0.5, 17.0, 0.0, Gas{}));
  for (int cycle = 0; cycle < 5; ++cycle) mg.cycle();
  std::mt19937 rng(28);
  const time::LuSgs settings{12.5, 1.0 + 1.0 / 3.0};
  for (const bool moving : {false, true}) {
    for (const double physical_rate : {0.0, 0.7}) {
      SCOPED_TRACE(std::string(moving ? "moving" : "fixed") +
                   (physical_rate > 0.0 ? ", dual time" : ", steady"));
      FlowLevel L = mg.finest();
      if (moving) {
        const grid::Metrics& m = L.block.metrics;
        L.block.face_speed = grid::FaceScalars{random_speeds(m.face_i, rng),
                                               random_speeds(m.face_j, rng),
                                               random_speeds(m.face_k, rng)};
      }
      L.physical_rate = physical_rate;
      FlowLevel cell_by_cell = L;
      const double rms = time::lu_sgs_step(L, settings);
      EXPECT_EQ(rms, cell_by_cell_lu_sgs_step(cell_by_cell, settings));
      int differing = 0;
      int moved = 0;
      int cut = 0;
      for (int k = 0; k < L.block.ck(); ++k) {
        for (int j = 0; j < L.block.cj(); ++j) {
          for (int i = 0; i < L.block.ci(); ++i) {
            const bool same =
                std::memcmp(&L.Q(i, j, k), &cell_by_cell.Q(i, j, k), sizeof(Cons)) == 0 &&
                std::memcmp(&L.U(i, j, k), &cell_by_cell.U(i, j, k), sizeof(Cons)) == 0;
            differing += same ? 0 : 1;
            moved += L.Q(i, j, k).q.squaredNorm() > 0.0 ? 1 : 0;
            cut += k == 0 && L.block.topology.is_cut_face(i, j) ? 1 : 0;
          }
        }
      }
      EXPECT_EQ(differing, 0);
      EXPECT_GT(cut, 0);
      EXPECT_EQ(L.bc.j, bc::Side::kPeriodic);
      EXPECT_GT(moved, L.block.ci() * L.block.cj() * L.block.ck() / 2);
    }
  }
}

}  // namespace
}  // namespace rollsim::flow
