// SPDX-License-Identifier: MIT
// A steady flow solution as HDF5: the conservative state of every cell, the resolved case it
// belongs to (JSON text and fingerprint), the node coordinates it was computed on and the
// convergence figures; readable with h5py alone. Restarting from it (steady.restart) reproduces
// the state exactly, so a sweep in phi can follow a branch.
//
//   /solution/U        float64 [nk-1][nj-1][ni-1][5]: rho, rho u, rho v, rho w, rho E
//   /grid/x, /grid/y, /grid/z   float64 [nk][nj][ni]
//   attributes of /: layout_version, case (JSON), case_fingerprint, cycles,
//   residual_drop_orders
#pragma once

#include <string>

#include "core/array3.hpp"
#include "core/state.hpp"
#include "core/vec3.hpp"
#include "io/hdf5_file.hpp"

namespace rollsim::io {

inline constexpr long kSolutionLayoutVersion = 1;

struct SolutionFile {
  std::string case_json;
  std::string case_fingerprint;
  long cycles = 0;
  double residual_drop_orders = 0.0;
  Array3<Vec3> nodes;
  Array3<Cons> U;
};

// Written atomically (temporary file, fsync, rename).
void write_solution_hdf5(const std::string& path, const SolutionFile& file);

// Throws std::runtime_error naming the file and the missing or inconsistent item.
SolutionFile read_solution_hdf5(const std::string& path);

// Cell states as one float64 dataset [nk][nj][ni][5] (rho, rho u, rho v, rho w, rho E; named by
// its `variables` attribute), shared by every rollsim file that carries a flow state. Reading
// checks the rank and the five variables; any dimension may be zero (an empty state).
void write_cons_dataset(Hdf5File& file, const std::string& name, const Array3<Cons>& U);
Array3<Cons> read_cons_dataset(const Hdf5File& file, const std::string& name);

}  // namespace rollsim::io
