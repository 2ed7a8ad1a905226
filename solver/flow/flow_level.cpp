// SPDX-License-Identifier: MIT
#include "flow/flow_level.hpp"

#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

namespace rollsim::flow {

FlowLevel make_flow_level(grid::Block block,
                          const bc::BlockBoundaries& bc,
                          const flux::Scheme& scheme,
                          const Gas& gas,
                          const Prim& free_stream) {
  const int ni = block.ci();
  const int nj = block.cj();
  const int nk = block.ck();
  const Cons u_inf = to_cons(free_stream, gas);
  // The wall pressure follows the scheme (bc::wall_pressure), on every level alike.
  bc::BlockBoundaries boundaries = bc;
  boundaries.wall = std::holds_alternative<flux::Upwind>(scheme) ? bc::WallPressure::kCharacteristic
                                                                 : bc::WallPressure::kExtrapolated;
  FlowLevel level{std::move(block),
                  boundaries,
                  scheme,
                  gas,
                  free_stream,
                  Field<Cons>(ni, nj, nk, u_inf),
                  Field<Prim>(ni, nj, nk, free_stream),
                  Array3<Cons>(),
                  Array3<Cons>(ni, nj, nk, Cons()),
                  Array3<Cons>(),
                  Array3<Cons>(),
                  Array3<Vec3>(ni, nj, nk, Vec3::Zero()),
                  Array3<double>(ni, nj, nk, 0.0),
                  0.0,
                  Array3<Cons>()};
  return level;
}

Array3<Cons> interior_state(const FlowLevel& L) {
  Array3<Cons> U(L.block.ci(), L.block.cj(), L.block.ck(), Cons());
#pragma omp parallel for
  for (int k = 0; k < U.nk(); ++k) {
    for (int j = 0; j < U.nj(); ++j) {
      for (int i = 0; i < U.ni(); ++i) U(i, j, k) = L.U(i, j, k);
    }
  }
  return U;
}

void set_interior_state(FlowLevel& L, const Array3<Cons>& U, const char* what) {
  if (U.ni() != L.block.ci() || U.nj() != L.block.cj() || U.nk() != L.block.ck()) {
    throw std::invalid_argument(std::string(what) +
                                ": the solution's cells do not match the grid's");
  }
#pragma omp parallel for
  for (int k = 0; k < U.nk(); ++k) {
    for (int j = 0; j < U.nj(); ++j) {
      for (int i = 0; i < U.ni(); ++i) L.U(i, j, k) = U(i, j, k);
    }
  }
  bc::update_primitives_and_ghosts(L.block, L.bc, L.free_stream, L.gas, L.U, L.W);
}

}  // namespace rollsim::flow
