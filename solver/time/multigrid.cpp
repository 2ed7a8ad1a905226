// SPDX-License-Identifier: MIT
#include "time/multigrid.hpp"

#include <utility>

#include "core/parallel.hpp"
#include "flow/residual.hpp"
#include "grid/grid_motion.hpp"

namespace rollsim::time {
namespace {

double smoothing_of(const NumericsSettings& n) {
  return n.smoothing < 0.0 ? smoothing_for_cfl(n.cfl) : n.smoothing;
}

ResidualSmoother smoother_for(const flow::FlowLevel& L, double eps) {
  return ResidualSmoother(
      L.block.ci(), L.block.cj(), L.block.ck(), eps, L.bc.j == bc::Side::kPeriodic);
}

// Coarse face (node plane P, cell column a, b) is the fine faces of plane plan(P) over the fine
// cells of columns a, b; a face-additive quantity (x_t . S) is their sum.
grid::FaceScalars coarse_face_sums(const grid::FaceScalars& fine, const grid::Coarsening& plan) {
  const auto& I = plan.i.nodes;
  const auto& J = plan.j.nodes;
  const auto& K = plan.k.nodes;
  const int ni = static_cast<int>(I.size());
  const int nj = static_cast<int>(J.size());
  const int nk = static_cast<int>(K.size());
  grid::FaceScalars c{Array3<double>(ni, nj - 1, nk - 1, 0.0),
                      Array3<double>(ni - 1, nj, nk - 1, 0.0),
                      Array3<double>(ni - 1, nj - 1, nk, 0.0)};
  const auto sum = [](const Array3<double>& f, int i0, int i1, int j0, int j1, int k0, int k1) {
    double s = 0.0;
    for (int k = k0; k < k1; ++k) {
      for (int j = j0; j < j1; ++j) {
        for (int i = i0; i < i1; ++i) s += f(i, j, k);
      }
    }
    return s;
  };
#pragma omp parallel for if (worth_threads(fine.i.size()))
  for (int k = 0; k < nk; ++k) {
    for (int j = 0; j < nj; ++j) {
      for (int i = 0; i < ni; ++i) {
        if (j < nj - 1 && k < nk - 1) {
          c.i(i, j, k) = sum(fine.i, I[i], I[i] + 1, J[j], J[j + 1], K[k], K[k + 1]);
        }
        if (i < ni - 1 && k < nk - 1) {
          c.j(i, j, k) = sum(fine.j, I[i], I[i + 1], J[j], J[j] + 1, K[k], K[k + 1]);
        }
        if (i < ni - 1 && j < nj - 1) {
          c.k(i, j, k) = sum(fine.k, I[i], I[i + 1], J[j], J[j + 1], K[k], K[k] + 1);
        }
      }
    }
  }
  return c;
}

}  // namespace

Multigrid::Multigrid(flow::FlowLevel fine,
                     const NumericsSettings& numerics,
                     const MultigridOptions& options,
                     const PseudoTime& pseudo_time)
    : options_(options), pseudo_time_(pseudo_time) {
  if (numerics.smoother == SmootherKind::kLuSgs) {
    lu_sgs_ = LuSgs{numerics.lu_sgs.cfl, numerics.lu_sgs.omega};
    lu_sgs_coarse_ = numerics.scheme == SchemeKind::kRoeMuscl;
  }
  const double eps = smoothing_of(numerics);
  // RK5's residual smoothing, on the levels it smooths.
  const auto rk5_smoother = [&](const flow::FlowLevel& L, int l) {
    return lu_sgs_on(l) ? ResidualSmoother() : smoother_for(L, eps);
  };
  levels_.push_back(std::move(fine));
  smoothers_.push_back(rk5_smoother(levels_.front(), 0));
  restricted_.emplace_back();
  while (static_cast<int>(levels_.size()) < options.levels) {
    const flow::FlowLevel& f = levels_.back();
    grid::Coarsening plan = grid::plan_coarsening(f.block.topology);
    if (!grid::coarsens(f.block.topology, plan)) break;
    grid::Block coarse_block = grid::make_block(grid::coarse_topology(f.block.topology, plan),
                                                grid::coarse_nodes(f.block.nodes, plan));
    const int l = static_cast<int>(levels_.size());
    flow::FlowLevel coarse = flow::make_flow_level(
        std::move(coarse_block), f.bc, flux::make_scheme(numerics, l), f.gas, f.free_stream);
    const bool periodic = f.bc.j == bc::Side::kPeriodic;
    prolongation_.push_back({grid::prolongation_weights(plan.i, false),
                             grid::prolongation_weights(plan.j, periodic),
                             grid::prolongation_weights(plan.k, false)});
    plans_.push_back(std::move(plan));
    restricted_.emplace_back(coarse.block.ci(), coarse.block.cj(), coarse.block.ck(), Cons());
    smoothers_.push_back(rk5_smoother(coarse, l));
    levels_.push_back(std::move(coarse));
  }
}

std::vector<grid::Block> Multigrid::level_blocks(grid::Block fine) const {
  std::vector<grid::Block> blocks;
  blocks.push_back(std::move(fine));
  for (std::size_t l = 1; l < levels_.size(); ++l) {
    blocks.push_back(grid::make_block(levels_[l].block.topology,
                                      grid::coarse_nodes(blocks.back().nodes, plans_[l - 1])));
  }
  return blocks;
}

void Multigrid::roll_levels(const std::vector<grid::Block>& at_rest, double phi) {
  for (std::size_t l = 0; l < levels_.size(); ++l) {
    grid::roll_block(at_rest[l], phi, levels_[l].block);
  }
}

void Multigrid::set_face_speeds(grid::FaceScalars fine) {
  levels_.front().block.face_speed = std::move(fine);
  for (std::size_t l = 1; l < levels_.size(); ++l) {
    levels_[l].block.face_speed = coarse_face_sums(levels_[l - 1].block.face_speed, plans_[l - 1]);
  }
}

std::unique_ptr<Multigrid> make_multigrid(flow::FlowLevel fine, const NumericsSettings& numerics) {
  const MultigridSettings& mg = numerics.multigrid;
  return std::make_unique<Multigrid>(
      std::move(fine),
      numerics,
      MultigridOptions{mg.levels, mg.cycle, mg.pre_sweeps, mg.post_sweeps},
      PseudoTime{numerics.cfl,
                 numerics.scheme == SchemeKind::kRoeMuscl ? upwind_rk5() : Rk5Coeffs{}});
}

void Multigrid::set_physical_rate(double rate) {
  for (flow::FlowLevel& L : levels_) L.physical_rate = rate;
}

double Multigrid::cycle() {
  const double residual = fine_step();
  if (levels() > 1) correct_from(1);
  return residual;
}

double Multigrid::fine_step() { return smooth(0); }

double Multigrid::fine_residual() { return residual_rms(levels_.front(), pseudo_time_.cfl); }

bool Multigrid::lu_sgs_on(int l) const { return lu_sgs_ && (l == 0 || lu_sgs_coarse_); }

double Multigrid::smooth(int l) {
  if (lu_sgs_on(l)) return lu_sgs_step(levels_[l], *lu_sgs_);
  return rk5_step(levels_[l], smoothers_[l], pseudo_time_);
}

void Multigrid::correct_from(int coarse) {
  restrict_to(coarse);
  const int visits = options_.cycle == CycleKind::kW ? 2 : 1;
  for (int v = 0; v < visits; ++v) visit(coarse);
  prolong_correction(coarse);
}

void Multigrid::visit(int l) {
  for (int s = 0; s < options_.pre_sweeps; ++s) smooth(l);
  if (l + 1 < levels()) {
    correct_from(l + 1);
    for (int s = 0; s < options_.post_sweeps; ++s) smooth(l);
  }
}

// U_c = sum V_f U_f / sum V_f; P_c = sum R_f(U_f) - R_c(U_c).
void Multigrid::restrict_to(int c) {
  flow::FlowLevel& F = levels_[c - 1];
  flow::FlowLevel& C = levels_[c];
  const grid::Coarsening& plan = plans_[c - 1];
  full_residual(F, pseudo_time_.cfl);  // F.Q = R_f(U_f)
  if (C.forcing.empty()) C.forcing = Array3<Cons>(C.block.ci(), C.block.cj(), C.block.ck(), Cons());
#pragma omp parallel for if (worth_threads(F.Q.size()))
  for (int kc = 0; kc < C.block.ck(); ++kc) {
    for (int jc = 0; jc < C.block.cj(); ++jc) {
      for (int ic = 0; ic < C.block.ci(); ++ic) {
        Vec5 state = Vec5::Zero();
        Vec5 residual = Vec5::Zero();
        double volume = 0.0;
        for (int k = plan.k.nodes[kc]; k < plan.k.nodes[kc + 1]; ++k) {
          for (int j = plan.j.nodes[jc]; j < plan.j.nodes[jc + 1]; ++j) {
            for (int i = plan.i.nodes[ic]; i < plan.i.nodes[ic + 1]; ++i) {
              const double v = F.block.metrics.volume(i, j, k);
              state += v * F.U(i, j, k).q;
              residual += F.Q(i, j, k).q;
              volume += v;
            }
          }
        }
        C.U(ic, jc, kc) = Cons(Vec5(state / volume));
        C.forcing(ic, jc, kc) = Cons(residual);
      }
    }
  }
  // The forcing is relative to the coarse residual without forcing.
  Array3<Cons> summed = std::move(C.forcing);
  C.forcing = Array3<Cons>();
  full_residual(C, pseudo_time_.cfl);
  const std::size_t n = summed.size();
#pragma omp parallel for if (worth_threads(n))
  for (std::size_t cell = 0; cell < n; ++cell) {
    summed.data()[cell].q -= C.Q.data()[cell].q;
  }
  C.forcing = std::move(summed);
  Array3<Cons>& start = restricted_[c];
#pragma omp parallel for if (worth_threads(start.size()))
  for (int kc = 0; kc < C.block.ck(); ++kc) {
    for (int jc = 0; jc < C.block.cj(); ++jc) {
      for (int ic = 0; ic < C.block.ci(); ++ic) start(ic, jc, kc) = C.U(ic, jc, kc);
    }
  }
}

// U_f += I (U_c - U_c^0), cell by cell, where the corrected state stays physical.
void Multigrid::prolong_correction(int c) {
  flow::FlowLevel& F = levels_[c - 1];
  const flow::FlowLevel& C = levels_[c];
  const Array3<Cons>& start = restricted_[c];
  const auto& [pi, pj, pk] = prolongation_[c - 1];
  Array3<Cons> delta(C.block.ci(), C.block.cj(), C.block.ck(), Cons());
#pragma omp parallel for if (worth_threads(delta.size()))
  for (int kc = 0; kc < C.block.ck(); ++kc) {
    for (int jc = 0; jc < C.block.cj(); ++jc) {
      for (int ic = 0; ic < C.block.ci(); ++ic) {
        delta(ic, jc, kc).q = C.U(ic, jc, kc).q - start(ic, jc, kc).q;
      }
    }
  }
#pragma omp parallel for if (worth_threads(F.Q.size()))
  for (int k = 0; k < F.block.ck(); ++k) {
    for (int j = 0; j < F.block.cj(); ++j) {
      for (int i = 0; i < F.block.ci(); ++i) {
        Vec5 d = Vec5::Zero();
        const int ks[2] = {pk.lo[k], pk.hi[k]};
        const int js[2] = {pj.lo[j], pj.hi[j]};
        const int is[2] = {pi.lo[i], pi.hi[i]};
        const double wk[2] = {1.0 - pk.w[k], pk.w[k]};
        const double wj[2] = {1.0 - pj.w[j], pj.w[j]};
        const double wi[2] = {1.0 - pi.w[i], pi.w[i]};
        for (int a = 0; a < 2; ++a) {
          for (int b = 0; b < 2; ++b) {
            for (int e = 0; e < 2; ++e) d += (wk[a] * wj[b] * wi[e]) * delta(is[e], js[b], ks[a]).q;
          }
        }
        const Cons corrected(Vec5(F.U(i, j, k).q + d));
        if (admissible(corrected, F.gas)) F.U(i, j, k) = corrected;
      }
    }
  }
}

}  // namespace rollsim::time
