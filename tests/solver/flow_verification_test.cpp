// SPDX-License-Identifier: MIT
// Verification of the steady flow solver: the order of accuracy of both schemes on a manufactured
// solution, discrete conservation on the deformed C-O grid, the mirror symmetry and antisymmetry
// of the wing's solution, bitwise independence of the thread count, and the multigrid speed-up.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "flow/free_stream.hpp"
#include "flow/residual.hpp"
#include "flow/steady.hpp"
#include "grid/c_o_grid.hpp"
#include "grid/deformation.hpp"
#include "manufactured_solution.hpp"
#include "scheme_cases.hpp"
#include "time/multigrid.hpp"
#include "time/rk5.hpp"

namespace rollsim::flow {
namespace {

using rollsim::testing::distorted_box_node;
using rollsim::testing::manufactured_state;

const Gas kGas;

using rollsim::testing::kSchemes;
using rollsim::testing::SchemeCase;
constexpr auto kSchemeName = rollsim::testing::scheme_case_name;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// ---------------------------------------------------------------------------------------------
// Order of accuracy

// The centre of cell (i, j, k) of the distorted box, ghost cells included: the mean of its eight
// nodes, as grid::Block::cell_centre takes it.
Vec3 box_cell_centre(int i, int j, int k, int n) {
  Vec3 sum = Vec3::Zero();
  for (int dk = 0; dk < 2; ++dk) {
    for (int dj = 0; dj < 2; ++dj) {
      for (int di = 0; di < 2; ++di) sum += distorted_box_node(i + di, j + dj, k + dk, n);
    }
  }
  return 0.125 * sum;
}

// F(U_e(x_f)) . S of a face whose four nodes are given.
Cons exact_face_flux(const Vec3& S, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 centre = 0.25 * (a + b + c + d);
  return euler_flux(manufactured_state(centre, kGas), S, 0.0, kGas);
}

// The manufactured problem on n^3 cells: every ghost holds U_e at its centre, and the forcing P
// is minus the exact net outward flux of each cell, so that U_e solves R(U) + P = 0 up to the
// truncation error. The state starts from the mean flow.
FlowLevel manufactured_level(SchemeKind kind, int n) {
  const grid::CoGridTopology topology{n + 1, n + 1, n + 1, 0, n / 4, 0};
  Array3<Vec3> nodes(n + 1, n + 1, n + 1, Vec3::Zero());
  for (int k = 0; k <= n; ++k) {
    for (int j = 0; j <= n; ++j) {
      for (int i = 0; i <= n; ++i) nodes(i, j, k) = distorted_box_node(i, j, k, n);
    }
  }
  NumericsSettings numerics;
  numerics.scheme = kind;
  const Prim mean(1.0, Vec3(0.5, 0.2, 0.1), 1.0 / kGas.gamma);
  FlowLevel L = make_flow_level(grid::make_block(topology, std::move(nodes)),
                                bc::fixed_boundaries(),
                                flux::make_scheme(numerics, 0),
                                kGas,
                                mean);
  constexpr int g = Field<Prim>::kGhost;
  const auto interior = [n](int t) { return t >= 0 && t < n; };
  for (int k = -g; k < n + g; ++k) {
    for (int j = -g; j < n + g; ++j) {
      for (int i = -g; i < n + g; ++i) {
        if (interior(i) && interior(j) && interior(k)) continue;
        L.W(i, j, k) = manufactured_state(box_cell_centre(i, j, k, n), kGas);
        L.U(i, j, k) = to_cons(L.W(i, j, k), kGas);
      }
    }
  }
  const grid::Metrics& m = L.block.metrics;
  const Array3<Vec3>& x = L.block.nodes;
  const auto face_i = [&](int i, int j, int k) {
    return exact_face_flux(
        m.face_i(i, j, k), x(i, j, k), x(i, j + 1, k), x(i, j, k + 1), x(i, j + 1, k + 1));
  };
  const auto face_j = [&](int i, int j, int k) {
    return exact_face_flux(
        m.face_j(i, j, k), x(i, j, k), x(i + 1, j, k), x(i, j, k + 1), x(i + 1, j, k + 1));
  };
  const auto face_k = [&](int i, int j, int k) {
    return exact_face_flux(
        m.face_k(i, j, k), x(i, j, k), x(i + 1, j, k), x(i, j + 1, k), x(i + 1, j + 1, k));
  };
  L.forcing = Array3<Cons>(n, n, n, Cons());
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const Cons net = face_i(i + 1, j, k) - face_i(i, j, k) + face_j(i, j + 1, k) -
                         face_j(i, j, k) + face_k(i, j, k + 1) - face_k(i, j, k);
        L.forcing(i, j, k) = -net;
      }
    }
  }
  return L;
}

struct ManufacturedRun {
  int cycles = 0;
  double residual_drop = 0.0;  // orders
  double rho_error = 0.0;      // volume-weighted L2 norms of the error at the cell centres
  double p_error = 0.0;
};

// The pseudo time stepping of each scheme: the defaults for jst; for roe-muscl the unsmoothed
// CFL limit, since the hybrid RK5 coefficients are tuned to the JST dissipation and with the
// defaults (cfl 4, smoothing 0.5) the upwind residual falls by only about 3% a cycle here.
NumericsSettings manufactured_numerics(SchemeKind kind) {
  NumericsSettings numerics;
  numerics.scheme = kind;
  if (kind == SchemeKind::kRoeMuscl) {
    numerics.cfl = 2.3;
    numerics.smoothing = 0.0;
  }
  return numerics;
}

// Multigrid cycles from the mean flow until the residual has dropped 10 orders (400 at most),
// then the error of the converged solution.
ManufacturedRun solve_manufactured(SchemeKind kind, int n) {
  const NumericsSettings numerics = manufactured_numerics(kind);
  const MultigridSettings& c = numerics.multigrid;
  time::Multigrid mg(manufactured_level(kind, n),
                     numerics,
                     time::MultigridOptions{c.levels, c.cycle, c.pre_sweeps, c.post_sweeps},
                     time::PseudoTime{numerics.cfl, {}});
  ManufacturedRun run;
  const double first = mg.cycle();
  double residual = first;
  for (run.cycles = 1; run.cycles < 400 && residual > 1e-10 * first; ++run.cycles) {
    residual = mg.cycle();
  }
  run.residual_drop = std::log10(first / residual);
  const FlowLevel& L = mg.finest();
  double rho2 = 0.0;
  double p2 = 0.0;
  double volume = 0.0;
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const Prim exact = manufactured_state(L.block.cell_centre(i, j, k), kGas);
        const double v = L.block.metrics.volume(i, j, k);
        rho2 += v * std::pow(L.W(i, j, k).rho() - exact.rho(), 2);
        p2 += v * std::pow(L.W(i, j, k).p() - exact.p(), 2);
        volume += v;
      }
    }
  }
  run.rho_error = std::sqrt(rho2 / volume);
  run.p_error = std::sqrt(p2 / volume);
  return run;
}

class OrderOfAccuracy : public ::testing::TestWithParam<SchemeCase> {};

// Second order on smooth, non-orthogonal cells: the error of the converged discrete solution
// falls by about 4 when the cells halve.
TEST_P(OrderOfAccuracy, IsSecondOrderOnADistortedBox) {
  constexpr int kSizes[] = {8, 16};
  ManufacturedRun runs[2];
  for (int r = 0; r < 2; ++r) {
    const auto start = std::chrono::steady_clock::now();
    runs[r] = solve_manufactured(GetParam().kind, kSizes[r]);
    std::printf("%s N = %d: %d cycles, %.1f orders, L2 error rho %.3e p %.3e (%.1f s)\n",
                GetParam().name,
                kSizes[r],
                runs[r].cycles,
                runs[r].residual_drop,
                runs[r].rho_error,
                runs[r].p_error,
                seconds_since(start));
    ASSERT_GE(runs[r].residual_drop, 10.0) << "N = " << kSizes[r];
  }
  const double order_rho = std::log2(runs[0].rho_error / runs[1].rho_error);
  const double order_p = std::log2(runs[0].p_error / runs[1].p_error);
  std::printf("%s observed order: rho %.2f, p %.2f\n", GetParam().name, order_rho, order_p);
  RecordProperty("order_rho", std::to_string(order_rho));
  RecordProperty("order_p", std::to_string(order_p));
  EXPECT_GE(order_rho, 1.8);
  EXPECT_GE(order_p, 1.8);
}

INSTANTIATE_TEST_SUITE_P(Schemes, OrderOfAccuracy, kSchemes, kSchemeName);

// ---------------------------------------------------------------------------------------------
// Conservation

// Each variable: its free-stream value plus a plane wave of 30% of its scale over a few chords.
struct SmoothField {
  Vec5 mean;
  Vec5 scale;
  Vec3 wave[5];
  double phase[5];

  SmoothField(const Prim& free_stream, std::mt19937& rng) {
    std::uniform_real_distribution<double> wavenumber(-1.5, 1.5);
    std::uniform_real_distribution<double> angle(0.0, 2.0 * std::numbers::pi);
    mean = free_stream.q;
    scale << 1.0, 1.0, 1.0, 1.0, free_stream.p();
    for (int v = 0; v < 5; ++v) {
      wave[v] = Vec3(wavenumber(rng), wavenumber(rng), wavenumber(rng));
      phase[v] = angle(rng);
    }
  }

  Prim operator()(const Vec3& x) const {
    Prim w;
    for (int v = 0; v < 5; ++v) {
      w[v] = mean[v] + 0.3 * scale[v] * std::sin(wave[v].dot(x) + phase[v]);
    }
    return w;
  }
};

using CellIndex = std::array<int, 3>;

// The outward flux through an open (far-field or outflow) face of direction dir as
// flow/residual.cpp computes it, from the stencil of the two last cells of the line and the two
// ghosts beyond: cells[0], cells[1] | cells[2], cells[3].
Cons open_face_flux(const FlowLevel& L, int dir, const Vec3& S, const std::array<CellIndex, 4>& c) {
  const auto W = [&](int t) { return L.W(c[t][0], c[t][1], c[t][2]); };
  const auto U = [&](int t) { return L.U(c[t][0], c[t][1], c[t][2]); };
  if (const auto* jst = std::get_if<flux::Jst>(&L.scheme)) {
    const auto sensor = [&](int t) {
      return jst->pressure_sensor ? flux::jst_pressure_sensor(W(t - 1).p(), W(t).p(), W(t + 1).p())
                                  : 1.0;
    };
    // The ghost has no radius of its own: it takes that of the interior cell.
    const double lambda = L.phi(c[1][0], c[1][1], c[1][2])[dir];
    const Cons d = flux::jst_dissipation(
        jst->coeffs, lambda, flux::jst_face_sensor(sensor(1), sensor(2)), U(0), U(1), U(2), U(3));
    return flux::jst_central_flux(W(1), W(2), S, 0.0, L.gas) - d;
  }
  if (const auto* matrix = std::get_if<flux::JstMatrix>(&L.scheme)) {
    const auto sensor = [&](int t) {
      return flux::jst_pressure_sensor(W(t - 1).p(), W(t).p(), W(t + 1).p());
    };
    const Cons d = flux::jst_matrix_dissipation(matrix->coeffs,
                                                matrix->floors,
                                                L.phi(c[1][0], c[1][1], c[1][2])[dir],
                                                flux::jst_face_sensor(sensor(1), sensor(2)),
                                                U(0),
                                                U(1),
                                                U(2),
                                                U(3),
                                                W(1),
                                                W(2),
                                                S,
                                                0.0,
                                                L.gas);
    return flux::jst_central_flux(W(1), W(2), S, 0.0, L.gas) - d;
  }
  const auto& upwind = std::get<flux::Upwind>(L.scheme);
  const auto [left, right] = flux::muscl_face_states(W(0), W(1), W(2), W(3), upwind.muscl);
  return flux::roe_flux(left, right, S, 0.0, L.gas, upwind.roe);
}

class Conservation : public ::testing::TestWithParam<SchemeCase> {};

// The residuals of all cells add up to the net flux through the block's boundary: the outflow,
// the far field and the slip walls, computed here face by face. Every interior face, the O
// closure and the two sides of the wake cut must cancel, and the apex faces carry nothing, so a
// face that is missed or counted twice shows as a mismatch far above round-off.
TEST_P(Conservation, CellResidualsSumToTheBoundaryFlux) {
  const grid::CoGrid g = grid::generate_c_o_grid(grid::grid_preset("tiny"));
  Array3<Vec3> nodes = g.nodes;
  grid::ElevonDeformation(g, grid::ElevonSpec{}).deform(5.0, nodes);
  NumericsSettings numerics;
  numerics.scheme = GetParam().kind;
  const Prim w_inf = free_stream_state(0.5, 17.0, 10.0, kGas);
  FlowLevel L = make_flow_level(grid::make_block(g.topology, std::move(nodes)),
                                bc::c_o_boundaries(),
                                flux::make_scheme(numerics, 0),
                                kGas,
                                w_inf);
  std::mt19937 rng(2024);
  const SmoothField field(w_inf, rng);
  const int ni = L.block.ci();
  const int nj = L.block.cj();
  const int nk = L.block.ck();
  for (int k = 0; k < nk; ++k) {
    for (int j = 0; j < nj; ++j) {
      for (int i = 0; i < ni; ++i) {
        L.U(i, j, k) = to_cons(field(L.block.cell_centre(i, j, k)), kGas);
      }
    }
  }
  bc::update_primitives_and_ghosts(L.block, L.bc, L.free_stream, L.gas, L.U, L.W);
  update_time_step(L, numerics.cfl);
  convective_residual(L);
  Array3<Cons> D(ni, nj, nk, Cons());
  dissipative_residual(L, D);

  Vec5 total = Vec5::Zero();
  for (int k = 0; k < nk; ++k) {
    for (int j = 0; j < nj; ++j) {
      for (int i = 0; i < ni; ++i) total += L.Q(i, j, k).q - D(i, j, k).q;
    }
  }

  Vec5 boundary = Vec5::Zero();
  Vec5 magnitude = Vec5::Zero();  // the sum of |flux| over the boundary faces, the scale
  const auto add = [&](const Cons& F) {
    boundary += F.q;
    magnitude += F.q.cwiseAbs();
  };
  const grid::Metrics& m = L.block.metrics;
  int walls = 0;
  for (int k = 0; k < nk; ++k) {
    for (int j = 0; j < nj; ++j) {
      add(open_face_flux(L,
                         0,
                         m.face_i(ni, j, k),
                         {CellIndex{ni - 2, j, k}, {ni - 1, j, k}, {ni, j, k}, {ni + 1, j, k}}));
    }
  }
  for (int j = 0; j < nj; ++j) {
    for (int i = 0; i < ni; ++i) {
      add(open_face_flux(L,
                         2,
                         m.face_k(i, j, nk),
                         {CellIndex{i, j, nk - 2}, {i, j, nk - 1}, {i, j, nk}, {i, j, nk + 1}}));
      // Every body face off the wake cut is a slip wall (taken from the topology, not from
      // bc::is_wall_face, so that a cut treated as a wall fails). Its face vector points into
      // the flow: outward for the cell is -S.
      if (!L.block.topology.is_cut_face(i, j)) {
        const double p = bc::wall_pressure(L.block, L.bc, L.W, L.gas, i, j);
        add(Cons(0.0, -p * m.face_k(i, j, 0), 0.0));
        ++walls;
      }
    }
  }
  ASSERT_GT(walls, 0);
  ASSERT_LT(walls, ni * nj);  // the wake cut is there
  const Vec5 mismatch = (total - boundary).cwiseAbs().cwiseQuotient(magnitude);
  std::printf(
      "%s conservation: largest relative mismatch %.1e\n", GetParam().name, mismatch.maxCoeff());
  for (int v = 0; v < 5; ++v) {
    EXPECT_LE(std::abs(total[v] - boundary[v]), 1e-12 * magnitude[v])
        << "component " << v << ": cells " << total[v] << ", boundary " << boundary[v];
  }
}

INSTANTIATE_TEST_SUITE_P(Schemes, Conservation, kSchemes, kSchemeName);

// ---------------------------------------------------------------------------------------------
// Symmetry, threads and multigrid on the coarse wing grid

CaseSpec coarse_case(double phi_deg,
                     double delta_deg,
                     int cycles,
                     SchemeKind scheme = SchemeKind::kJst) {
  CaseSpec spec;
  spec.grid.preset = "coarse";
  spec.numerics.scheme = scheme;
  spec.steady.phi_deg = phi_deg;
  spec.steady.delta_deg = delta_deg;
  spec.steady.max_cycles = cycles;
  spec.steady.residual_drop = 15.0;  // beyond reach: every case runs all its cycles
  return spec;
}

// At phi = 0 and delta = 0 the wing, the grid and the free stream are symmetric in y -> -y, so
// the solution is: cell j mirrors cell nj - 2 - j with v reversed, and the rolling moment, the
// yawing moment and the side force vanish.
class WingSymmetry : public ::testing::TestWithParam<SchemeCase> {};

TEST_P(WingSymmetry, SolutionIsMirrorSymmetricWithoutRollOrDeflection) {
  SteadySolver solver(coarse_case(0.0, 0.0, 60, GetParam().kind));
  const SteadyOutcome out = solver.solve();
  const FlowLevel& L = solver.finest();
  const grid::CoGridTopology& t = L.block.topology;
  const Vec5 scale(1.0, 1.0, 1.0, 1.0, L.free_stream.p());
  const Vec5 mirror(1.0, 1.0, -1.0, 1.0, 1.0);
  double worst = 0.0;
  for (int k = 0; k < L.block.ck(); ++k) {
    for (int j = 0; j < L.block.cj(); ++j) {
      for (int i = 0; i < L.block.ci(); ++i) {
        const Vec5 a = L.W(i, j, k).q;
        const Vec5 b = L.W(i, t.mirror_cell_j(j), k).q.cwiseProduct(mirror);
        worst = std::max(worst, (a - b).cwiseQuotient(scale).cwiseAbs().maxCoeff());
      }
    }
  }
  std::printf(
      "%s symmetry: %d cycles, %.1f orders, max asymmetry %.2e, C_l %.2e C_n %.2e C_Y %.2e\n",
      GetParam().name,
      out.cycles,
      out.residual_drop_orders,
      worst,
      out.forces.Cl(),
      out.forces.Cn(),
      out.forces.CY);
  EXPECT_LT(worst, 1e-10);
  EXPECT_LT(std::abs(out.forces.Cl()), 1e-12);
  EXPECT_LT(std::abs(out.forces.Cn()), 1e-12);
  EXPECT_LT(std::abs(out.forces.CY), 1e-12);
}

// Rolling the wing, or deflecting the elevons, the other way gives the mirror-image flow and
// the opposite rolling moment, at every iteration count.
TEST_P(WingSymmetry, RollingMomentIsOddInRollAngleAndDeflection) {
  constexpr int kCycles = 20;
  const auto rolling_moment = [](double phi, double delta) {
    SteadySolver solver(coarse_case(phi, delta, kCycles, GetParam().kind));
    return solver.solve().forces.Cl();
  };
  const double phi_plus = rolling_moment(10.0, 0.0);
  const double phi_minus = rolling_moment(-10.0, 0.0);
  const double delta_plus = rolling_moment(0.0, 5.0);
  const double delta_minus = rolling_moment(0.0, -5.0);
  std::printf("%s: C_l(phi = +-10) = %.12e, %.12e; C_l(delta = +-5) = %.12e, %.12e\n",
              GetParam().name,
              phi_plus,
              phi_minus,
              delta_plus,
              delta_minus);
  EXPECT_GT(std::abs(phi_plus), 1e-4);
  EXPECT_GT(std::abs(delta_plus), 1e-4);
  EXPECT_LE(std::abs(phi_plus + phi_minus), 1e-8 * std::abs(phi_plus));
  EXPECT_LE(std::abs(delta_plus + delta_minus), 1e-8 * std::abs(delta_plus));
}

INSTANTIATE_TEST_SUITE_P(Schemes, WingSymmetry, kSchemes, kSchemeName);

// Every face flux is computed once and every sum runs in a fixed order, so the thread count
// changes nothing, to the bit.
void expect_same_bits_on_one_thread_and(int team, const CaseSpec& spec) {
  SCOPED_TRACE(std::to_string(team) + " threads");
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  SteadySolver one(spec);
  one.solve();
  omp_set_num_threads(team);
  SteadySolver two(spec);
  two.solve();
  omp_set_num_threads(threads);
  const Array3<Cons> a = one.state();
  const Array3<Cons> b = two.state();
  int differing = 0;
  for (std::size_t c = 0; c < a.size(); ++c) differing += a.data()[c] == b.data()[c] ? 0 : 1;
  EXPECT_EQ(differing, 0);
  const ForceCoefficients fa = one.forces();
  const ForceCoefficients fb = two.forces();
  EXPECT_EQ(fa.body_force, fb.body_force);
  EXPECT_EQ(fa.moment, fb.moment);
  EXPECT_EQ(fa.CL, fb.CL);
  EXPECT_EQ(fa.CD, fb.CD);
  EXPECT_EQ(fa.CY, fb.CY);
}

TEST(WingThreads, OneAndTwoThreadsGiveTheSameBits) {
  expect_same_bits_on_one_thread_and(2, coarse_case(10.0, 5.0, 10));
}

// LU-SGS's sweeps pipeline slabs of k over the j planes, each thread waiting on its neighbour
// slab: two threads, an odd team that oversubscribes the cores, and a team larger than the
// `coarse` grid's 8 k planes, whose empty slabs must still pass the planes on.
TEST(WingThreads, TheLuSgsSweepsGiveTheSameBitsOnAnyTeam) {
  for (SchemeKind scheme : {SchemeKind::kJst, SchemeKind::kRoeMuscl}) {
    CaseSpec spec = coarse_case(10.0, 5.0, 3, scheme);
    spec.numerics.smoother = SmootherKind::kLuSgs;
    for (int team : {2, 3, 11}) expect_same_bits_on_one_thread_and(team, spec);
  }
}

// The first cycle at which the residual history has dropped by `orders`, or 0 if it never did.
int cycles_to_drop(const std::vector<CycleRecord>& history, double orders) {
  for (const CycleRecord& r : history) {
    if (std::log10(history.front().residual / r.residual) >= orders) return r.cycle;
  }
  return 0;
}

// The default W cycle on three levels converges the wing's flow 6 orders within 200 cycles and
// several times faster than the single grid.
TEST(WingMultigrid, ConvergesFasterThanTheSingleGrid) {
  CaseSpec spec = coarse_case(0.0, 0.0, 200);
  spec.steady.residual_drop = 6.0;
  SteadySolver multigrid(spec);
  ASSERT_EQ(multigrid.levels(), 3);
  auto start = std::chrono::steady_clock::now();
  const SteadyOutcome mg = multigrid.solve();
  const double mg_seconds = seconds_since(start);
  EXPECT_TRUE(mg.converged) << mg.residual_drop_orders << " orders in " << mg.cycles;

  constexpr double kDrop = 3.0;  // the single grid needs about 440 cycles
  spec.numerics.multigrid.levels = 1;
  spec.steady.residual_drop = kDrop;
  spec.steady.max_cycles = 1500;
  SteadySolver single(spec);
  start = std::chrono::steady_clock::now();
  const SteadyOutcome sg = single.solve();
  const double sg_seconds = seconds_since(start);
  const int mg_cycles = cycles_to_drop(mg.history, kDrop);
  std::printf(
      "multigrid: %.1f orders in %d cycles (%.1f s), %.0f in %d; single grid %.0f in %d "
      "(%.1f s)\n",
      mg.residual_drop_orders,
      mg.cycles,
      mg_seconds,
      kDrop,
      mg_cycles,
      kDrop,
      sg.cycles,
      sg_seconds);
  ASSERT_TRUE(sg.converged) << sg.residual_drop_orders << " orders in " << sg.cycles;
  ASSERT_GT(mg_cycles, 0);
  EXPECT_GE(sg.cycles, 3 * mg_cycles);
}

// The upwind scheme at its defaults converges on the wing: 3 orders in 123 cycles. With the wall
// pressure only extrapolated (no acoustic term at the wall face) its residual stalled at about 1.3
// orders, in a limit cycle of the wall cells beside the sharp leading edge.
TEST(WingMultigrid, ConvergesTheUpwindScheme) {
  CaseSpec spec = coarse_case(0.0, 0.0, 300, SchemeKind::kRoeMuscl);
  spec.steady.residual_drop = 3.0;
  SteadySolver solver(spec);
  const SteadyOutcome out = solver.solve();
  std::printf("roe-muscl: %.2f orders in %d cycles, C_L %.5f; 2 orders at cycle %d\n",
              out.residual_drop_orders,
              out.cycles,
              out.forces.CL,
              cycles_to_drop(out.history, 2.0));
  EXPECT_TRUE(out.converged) << out.residual_drop_orders << " orders in " << out.cycles;
}

// The implicit smoother changes how the solution is reached, not the solution: with LU-SGS on the
// finest level the W cycle takes the JST flow on `coarse` 6 orders down within 150 cycles (110;
// RK5 takes 114) to the forces RK5 converges to.
TEST(WingMultigrid, LuSgsConvergesToTheSolutionOfRk5) {
  CaseSpec spec = coarse_case(0.0, 0.0, 150);
  spec.steady.residual_drop = 6.0;
  const SteadyOutcome rk5 = SteadySolver(spec).solve();
  spec.numerics.smoother = SmootherKind::kLuSgs;
  const SteadyOutcome lu_sgs = SteadySolver(spec).solve();
  std::printf("jst: RK5 6 orders in %d cycles, C_L %.8f; LU-SGS in %d, C_L %.8f\n",
              rk5.cycles,
              rk5.forces.CL,
              lu_sgs.cycles,
              lu_sgs.forces.CL);
  ASSERT_TRUE(rk5.converged);
  EXPECT_TRUE(lu_sgs.converged) << lu_sgs.residual_drop_orders << " orders in " << lu_sgs.cycles;
  EXPECT_NEAR(lu_sgs.forces.CL, rk5.forces.CL, 1e-5);
  EXPECT_NEAR(lu_sgs.forces.CD, rk5.forces.CD, 1e-5);
  EXPECT_NEAR(lu_sgs.forces.Cm(), rk5.forces.Cm(), 1e-5);
}

// With LU-SGS on every level the upwind scheme reaches 3 orders in fewer cycles than with RK5
// (about 100 against 123), each cycle cheaper.
TEST(WingMultigrid, LuSgsConvergesTheUpwindScheme) {
  CaseSpec spec = coarse_case(0.0, 0.0, 115, SchemeKind::kRoeMuscl);
  spec.steady.residual_drop = 3.0;
  spec.numerics.smoother = SmootherKind::kLuSgs;
  const SteadyOutcome out = SteadySolver(spec).solve();
  std::printf("roe-muscl with LU-SGS: %.2f orders in %d cycles, C_L %.5f\n",
              out.residual_drop_orders,
              out.cycles,
              out.forces.CL);
  EXPECT_TRUE(out.converged) << out.residual_drop_orders << " orders in " << out.cycles;
}

// A restart measures its drop from its own first residual, or with drop_from free-stream from
// the free stream's, the cold start's first: a restart from a solution converged 3 orders then
// stops after one cycle, where from its own residual 10 cycles do not give it 3 orders more.
// The forces and breakdown a solve ends with are those of the state it hands on (after the last
// coarse-grid correction), so that a solution file and the figures reported with it agree.
TEST(WingRestart, TheFinalForcesAndBreakdownAreThoseOfTheFinalState) {
  const CaseSpec spec = coarse_case(10.0, 0.0, 12);
  SteadySolver solver(spec);
  const SteadyOutcome out = solver.solve();
  SteadySolver again(spec);
  again.set_state(solver.state());
  const ForceCoefficients f = again.forces();
  EXPECT_EQ(out.forces.CL, f.CL);
  EXPECT_EQ(out.forces.Cl(), f.Cl());
  const VortexBreakdown a = solver.breakdown();
  const VortexBreakdown b = again.breakdown();
  ASSERT_EQ(a.port.core.size(), b.port.core.size());
  for (std::size_t n = 0; n < a.port.core.size(); ++n) {
    EXPECT_EQ(a.port.core[n].axial_velocity, b.port.core[n].axial_velocity);
  }
}

TEST(WingRestart, DropFromTheFreeStreamStopsAConvergedRestartAtOnce) {
  CaseSpec spec = coarse_case(10.0, 0.0, 200);
  spec.steady.residual_drop = 3.0;
  SteadySolver cold(spec);
  const SteadyOutcome converged = cold.solve();
  ASSERT_TRUE(converged.converged);

  spec.steady.drop_from = DropFromKind::kFreeStream;
  const SteadyOutcome cold_again = SteadySolver(spec).solve();  // from the free stream: the same
  EXPECT_EQ(cold_again.cycles, converged.cycles);
  EXPECT_EQ(cold_again.forces.CL, converged.forces.CL);

  SteadySolver warm(spec);
  warm.set_state(cold.state());
  const SteadyOutcome at_once = warm.solve();
  EXPECT_EQ(at_once.cycles, 1);
  EXPECT_TRUE(at_once.converged);
  EXPECT_GE(at_once.residual_drop_orders, converged.residual_drop_orders);
  const double reference =
      at_once.history.front().residual * std::pow(10.0, at_once.residual_drop_orders);
  EXPECT_NEAR(reference, converged.history.front().residual, 1e-10 * reference);
  EXPECT_EQ(at_once.history.front().drop_orders, at_once.residual_drop_orders);

  spec.steady.drop_from = DropFromKind::kStart;
  spec.steady.max_cycles = 10;
  SteadySolver own(spec);
  own.set_state(cold.state());
  const SteadyOutcome from_own = own.solve();
  EXPECT_FALSE(from_own.converged) << from_own.residual_drop_orders;
  EXPECT_EQ(from_own.cycles, 10);
}

}  // namespace
}  // namespace rollsim::flow
