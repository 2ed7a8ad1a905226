// SPDX-License-Identifier: MIT
// The aerodynamic database (flow/aero_database.hpp) as HDF5, and the checkpoint of its builder,
// both readable with h5py or h5dump alone and written atomically (temporary file, fsync,
// rename). Every dataset is Fletcher32-checked and every object header checksummed, so a
// damaged file is refused, never used; numbers read back bit for bit.
//
// database.h5 (kind "aero-database"):
//   attributes of /: layout_version, kind, case (JSON), build, alpha_deg, mach, and the damping
//     figures below
//   /phi_deg, /delta_deg             float64: the database's roll angles and deflections [deg]
//   /points/<field>                  1-D, one element per point in the order computed: phi_deg,
//     delta_deg, up (int64, 1: the up sweep), CL, CD, CY (wind axes), CX, CY_body, CZ (body
//     axes), Cl, Cm, Cn, CL_port, Cl_port, CL_starboard, Cl_starboard, cycles (int64),
//     residual_drop_orders, converged (int64), then x / c_r of vortex breakdown (NaN: none over
//     the wing) by the primary criterion, breakdown_port_x and breakdown_starboard_x, and by the
//     others, breakdown_<side>_deceleration_x, _total_pressure_x and _helicity_x
//     (flow::kPointBreakdownFields). Files written before points kept the four criteria lack
//     the latter six; they read as none.
//   /table/phi_deg, /table/up/cl, /table/up/cl_delta, /table/down/cl, /table/down/cl_delta, and
//     /table@clp: the level-2 table (flow::table_of; cl_delta per rad)
// The damping figures, attributes of /: damping (int64, 1 if identified), then clp, cl0,
//   cl_phi, clp_r_squared, clp_samples, predicted_frequency and clp_free_decay (NaN: none),
//   free_decay_fit (int64, 1 if fitted) and free_decay_<field> for each dynamics::DampedFit field.
//
// database checkpoint (kind "rollsim database checkpoint"): attributes of /: layout_version,
//   kind, fingerprint, run_id, case (JSON), build, items_done, the damping figures; /points as
//   above; /restart float64 [nk][nj][ni][5] (empty at a sweep start).
#pragma once

#include <string>

#include "flow/aero_database.hpp"
#include "io/checkpoint.hpp"

namespace rollsim::io {

inline constexpr long kAeroDatabaseLayoutVersion = 1;
inline constexpr long kDatabaseCheckpointLayoutVersion = 1;

struct AeroDatabaseFile {
  std::string case_json;  // the resolved case it was computed for
  flow::AeroDatabase database;
};

// Throws std::invalid_argument if the database is not complete (table_of needs every point and
// the damping).
void write_aero_database(const std::string& path,
                         const flow::AeroDatabase& database,
                         const std::string& case_json);

// Throws std::runtime_error naming the file and the item that is missing, inconsistent or
// damaged.
AeroDatabaseFile read_aero_database(const std::string& path);

struct DatabaseCheckpoint {
  CheckpointMeta meta;
  flow::DatabaseBuilder::State state;
};

void write_database_checkpoint(const std::string& path,
                               const CheckpointMeta& meta,
                               const flow::DatabaseBuilder::State& state);

// Bit for bit what was written; throws std::runtime_error like read_aero_database.
DatabaseCheckpoint read_database_checkpoint(const std::string& path);

}  // namespace rollsim::io
