// SPDX-License-Identifier: MIT
#include "flow/steady.hpp"

#include <cmath>
#include <stdexcept>

#include "bc/boundaries.hpp"
#include "flow/diverged.hpp"
#include "flow/free_stream.hpp"
#include "grid/c_o_grid.hpp"
#include "grid/deformation.hpp"

namespace rollsim::flow {

grid::GridSpec grid_spec_of(const GridSettings& s) {
  grid::GridSpec g = grid::grid_preset(s.preset);
  if (s.dims) grid::set_dims(g, (*s.dims)[0], (*s.dims)[1], (*s.dims)[2]);
  g.farfield_upstream = s.farfield_upstream;
  g.wake_length = s.wake_length;
  grid::validate(g);
  return g;
}

SteadySolver::SteadySolver(const CaseSpec& spec) : spec_(spec) {
  validate(spec_);
  // The grid's nodes move into the block, so that the solver's peak memory holds one copy.
  grid::CoGrid grid = grid::generate_c_o_grid(grid_spec_of(spec_.grid));
  if (spec_.steady.delta_deg != 0.0) {
    grid::ElevonDeformation(grid, grid::ElevonSpec{}).deform(spec_.steady.delta_deg, grid.nodes);
  }
  build(grid.topology, std::move(grid.nodes));
}

SteadySolver::SteadySolver(const CaseSpec& spec,
                           const grid::CoGridTopology& topology,
                           Array3<Vec3> nodes)
    : spec_(spec) {
  validate(spec_);
  build(topology, std::move(nodes));
}

void SteadySolver::build(const grid::CoGridTopology& topology, Array3<Vec3> nodes) {
  const Gas gas{spec_.flow.gamma};
  const Prim free_stream =
      free_stream_state(spec_.flow.mach, spec_.flow.alpha_deg, spec_.steady.phi_deg, gas);
  FlowLevel fine = make_flow_level(grid::make_block(topology, std::move(nodes)),
                                   bc::c_o_boundaries(),
                                   flux::make_scheme(spec_.numerics, 0),
                                   gas,
                                   free_stream);
  multigrid_ = time::make_multigrid(std::move(fine), spec_.numerics);
}

void SteadySolver::set_state(const Array3<Cons>& U) {
  if (spec_.steady.drop_from == DropFromKind::kFreeStream && !free_stream_residual_) {
    free_stream_residual_ = multigrid_->fine_residual();
  }
  set_interior_state(multigrid_->finest(), U, "steady.restart");
}

Array3<Cons> SteadySolver::state() const { return interior_state(multigrid_->finest()); }

ForceCoefficients SteadySolver::forces() const {
  const FlowLevel& L = multigrid_->finest();
  return integrate_forces(L.block,
                          L.bc,
                          L.W,
                          L.gas,
                          L.free_stream.p(),
                          spec_.flow.alpha_deg,
                          spec_.steady.phi_deg,
                          force_references(spec_.motion));
}

VortexBreakdown SteadySolver::breakdown() const {
  const FlowLevel& L = multigrid_->finest();
  return detect_breakdown(L.block, L.W, L.free_stream, L.gas);
}

SteadyOutcome SteadySolver::solve(const std::function<void(const CycleRecord&)>& progress) {
  SteadyOutcome out;
  double first = 0.0;
  for (int cycle = 1; cycle <= spec_.steady.max_cycles; ++cycle) {
    const double residual = multigrid_->cycle();
    if (!std::isfinite(residual)) {
      throw Diverged("steady: the residual is not finite at cycle " + std::to_string(cycle) +
                     " (lower numerics.cfl?)");
    }
    if (cycle == 1) first = free_stream_residual_.value_or(residual);
    const ForceCoefficients f = forces();
    out.residual_drop_orders = first > 0.0 && residual > 0.0 ? std::log10(first / residual) : 0.0;
    const CycleRecord record{cycle, residual, f.CL, f.Cl(), out.residual_drop_orders};
    out.history.push_back(record);
    if (progress) progress(record);
    out.cycles = cycle;
    if (residual == 0.0 || out.residual_drop_orders >= spec_.steady.residual_drop) {
      out.converged = true;
      break;
    }
  }
  // The state is U after the last coarse-grid correction; W still holds the last smoothing's.
  // The final forces and breakdown, and the files written of them, describe U.
  FlowLevel& L = multigrid_->finest();
  bc::update_primitives_and_ghosts(L.block, L.bc, L.free_stream, L.gas, L.U, L.W);
  out.forces = forces();
  return out;
}

}  // namespace rollsim::flow
