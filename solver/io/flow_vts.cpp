// SPDX-License-Identifier: MIT
#include "io/flow_vts.hpp"

#include "bc/boundaries.hpp"
#include "flow/vortex_fields.hpp"
#include "io/vtk_writer.hpp"

namespace rollsim::io {
namespace {

// W lags U by the last coarse-grid correction (each smoother refreshes it first), so the
// primitives and their ghosts are formed afresh: the file shows the state that is saved.
Field<Prim> current_primitives(const flow::FlowLevel& L) {
  Field<Cons> U = L.U;
  Field<Prim> W = L.W;
  bc::update_primitives_and_ghosts(L.block, L.bc, L.free_stream, L.gas, U, W);
  return W;
}

}  // namespace

void write_flow_vts(const std::string& path, const flow::FlowLevel& L) {
  const int ni = L.block.ci();
  const int nj = L.block.cj();
  const int nk = L.block.ck();
  const Field<Prim> W = current_primitives(L);
  Array3<double> density(ni, nj, nk, 0.0);
  Array3<Vec3> velocity(ni, nj, nk, Vec3::Zero());
  Array3<double> pressure(ni, nj, nk, 0.0);
  Array3<double> mach(ni, nj, nk, 0.0);
  for (int k = 0; k < nk; ++k) {
    for (int j = 0; j < nj; ++j) {
      for (int i = 0; i < ni; ++i) {
        const Prim& w = W(i, j, k);
        density(i, j, k) = w.rho();
        velocity(i, j, k) = w.velocity();
        pressure(i, j, k) = w.p();
        mach(i, j, k) = w.velocity().norm() / sound_speed(w, L.gas);
      }
    }
  }
  const flow::VortexFields v = flow::vortex_fields(L.block, W, L.free_stream, L.gas);
  write_vts(path,
            L.block.nodes,
            {{"density", &density},
             {"velocity", &velocity},
             {"pressure", &pressure},
             {"mach", &mach},
             {"total_pressure_loss", &v.total_pressure_loss},
             {"helicity", &v.helicity},
             {"vorticity", &v.vorticity}});
}

}  // namespace rollsim::io
