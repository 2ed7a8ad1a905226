// SPDX-License-Identifier: MIT
#include "io/solution_hdf5.hpp"

#include <limits>
#include <stdexcept>
#include <vector>

#include "io/grid_hdf5.hpp"
#include "io/hdf5_file.hpp"

namespace rollsim::io {

void write_cons_dataset(Hdf5File& f, const std::string& name, const Array3<Cons>& U) {
  std::vector<double> values(U.size() * 5);
  for (std::size_t c = 0; c < U.size(); ++c) {
    for (int v = 0; v < 5; ++v) values[5 * c + v] = U.data()[c][v];
  }
  const std::vector<hsize_t> shape = {
      static_cast<hsize_t>(U.nk()), static_cast<hsize_t>(U.nj()), static_cast<hsize_t>(U.ni()), 5};
  f.write_dataset(name, shape, values.data());
  f.write_attribute(name, "variables", std::string("rho, rho u, rho v, rho w, rho E"));
}

Array3<Cons> read_cons_dataset(const Hdf5File& f, const std::string& name) {
  std::vector<hsize_t> shape;
  const std::vector<double> values = f.read_dataset(name, shape);
  constexpr hsize_t kMaxDim = std::numeric_limits<int>::max();
  if (shape.size() != 4 || shape[3] != 5 || shape[0] > kMaxDim || shape[1] > kMaxDim ||
      shape[2] > kMaxDim) {
    throw std::runtime_error(f.path() + ": " + name + " is not [nk][nj][ni][5]");
  }
  Array3<Cons> U(
      static_cast<int>(shape[2]), static_cast<int>(shape[1]), static_cast<int>(shape[0]), Cons());
  for (std::size_t c = 0; c < U.size(); ++c) {
    for (int v = 0; v < 5; ++v) U.data()[c][v] = values[5 * c + v];
  }
  return U;
}

void write_solution_hdf5(const std::string& path, const SolutionFile& s) {
  write_hdf5_atomically(path, kSolutionLayoutVersion, "rollsim steady solution", [&](Hdf5File& f) {
    f.write_attribute("/", "case", s.case_json);
    f.write_attribute("/", "case_fingerprint", s.case_fingerprint);
    f.write_attribute("/", "cycles", s.cycles);
    f.write_attribute("/", "residual_drop_orders", s.residual_drop_orders);
    f.create_group("/grid");
    write_node_datasets(f, s.nodes);
    f.create_group("/solution");
    write_cons_dataset(f, "/solution/U", s.U);
  });
}

SolutionFile read_solution_hdf5(const std::string& path) {
  const Hdf5File f = Hdf5File::open_read_only(path);
  f.require_layout_version("solution", kSolutionLayoutVersion);
  SolutionFile s;
  s.case_json = f.read_string_attribute("/", "case");
  s.case_fingerprint = f.read_string_attribute("/", "case_fingerprint");
  s.cycles = f.read_long_attribute("/", "cycles");
  s.residual_drop_orders = f.read_double_attribute("/", "residual_drop_orders");
  s.U = read_cons_dataset(f, "/solution/U");
  if (s.U.size() == 0) throw std::runtime_error(path + ": /solution/U has no cells");
  s.nodes = read_node_datasets(f, s.U.ni() + 1, s.U.nj() + 1, s.U.nk() + 1);
  return s;
}

}  // namespace rollsim::io
