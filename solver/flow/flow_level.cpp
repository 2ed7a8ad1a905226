// SPDX-License-Identifier: MIT
#include "flow/flow_level.hpp"

#include <utility>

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
  FlowLevel level{std::move(block),
                  bc,
                  scheme,
                  gas,
                  free_stream,
                  Field<Cons>(ni, nj, nk, u_inf),
                  Field<Prim>(ni, nj, nk, free_stream),
                  Array3<Cons>(ni, nj, nk, u_inf),
                  Array3<Cons>(ni, nj, nk, Cons()),
                  Array3<Cons>(ni, nj, nk, Cons()),
                  Array3<Cons>(ni, nj, nk, Cons()),
                  Array3<Vec3>(ni, nj, nk, Vec3::Zero()),
                  Array3<double>(ni, nj, nk, 0.0)};
  return level;
}

}  // namespace rollsim::flow
