// SPDX-License-Identifier: MIT
#include "io/solution_hdf5.hpp"

#include <stdexcept>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/grid_hdf5.hpp"
#include "io/hdf5_file.hpp"

namespace rollsim::io {

void write_solution_hdf5(const std::string& path, const SolutionFile& s) {
  write_atomically(path, [&](const std::string& tmp) {
    Hdf5File f = Hdf5File::create(tmp);
    f.write_attribute("/", "layout_version", kSolutionLayoutVersion);
    f.write_attribute("/", "kind", std::string("rollsim steady solution"));
    f.write_attribute("/", "case", s.case_json);
    f.write_attribute("/", "case_fingerprint", s.case_fingerprint);
    f.write_attribute("/", "cycles", s.cycles);
    f.write_attribute("/", "residual_drop_orders", s.residual_drop_orders);
    f.create_group("/grid");
    write_node_datasets(f, s.nodes);
    f.create_group("/solution");
    f.write_attribute("/solution", "variables", std::string("rho, rho u, rho v, rho w, rho E"));
    std::vector<double> values(s.U.size() * 5);
    for (std::size_t c = 0; c < s.U.size(); ++c) {
      for (int v = 0; v < 5; ++v) values[5 * c + v] = s.U.data()[c][v];
    }
    const std::vector<hsize_t> shape = {static_cast<hsize_t>(s.U.nk()),
                                        static_cast<hsize_t>(s.U.nj()),
                                        static_cast<hsize_t>(s.U.ni()),
                                        5};
    f.write_dataset("/solution/U", shape, values.data());
    f.flush();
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
  std::vector<hsize_t> shape;
  const std::vector<double> values = f.read_dataset("/solution/U", shape);
  if (shape.size() != 4 || shape[3] != 5 || shape[0] < 1 || shape[1] < 1 || shape[2] < 1) {
    throw std::runtime_error(path + ": /solution/U is not [nk-1][nj-1][ni-1][5]");
  }
  const int nk = static_cast<int>(shape[0]);
  const int nj = static_cast<int>(shape[1]);
  const int ni = static_cast<int>(shape[2]);
  s.nodes = read_node_datasets(f, ni + 1, nj + 1, nk + 1);
  s.U = Array3<Cons>(ni, nj, nk, Cons());
  for (std::size_t c = 0; c < s.U.size(); ++c) {
    for (int v = 0; v < 5; ++v) s.U.data()[c][v] = values[5 * c + v];
  }
  return s;
}

}  // namespace rollsim::io
