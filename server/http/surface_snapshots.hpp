// SPDX-License-Identifier: MIT
// The surface C_p snapshots of a run (RUN_DIR/snapshots/surface_cp_tau_<tau>.vtk, the legacy
// binary VTK of io/vtk_writer.cpp), read back for the API: the wing's upper surface over the
// planform as quads with one C_p each, port and starboard halves apart.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace rollsim::server {

struct SnapshotFile {
  double tau = 0.0;  // from the file name (three decimals)
  std::string path;
};

// The run directory's snapshot files, tau ascending; none when it has no snapshots/ yet.
// Temporary files of a snapshot being written are not snapshots.
std::vector<SnapshotFile> list_snapshots(const std::string& run_dir);

// The snapshot at `tau` (within the file name's rounding), or the latest when tau is not given;
// nullopt when there is none.
std::optional<SnapshotFile> find_snapshot(const std::vector<SnapshotFile>& snapshots,
                                          std::optional<double> tau);

// The upper surface of one snapshot, in body axes and root chords:
//   {"tau", "file", "grid": {ni, nj, i_trailing_edge, quadrant},
//    "points": [[x, y], ...],
//    "port": {"quads": [[p0, p1, p2, p3], ...], "cp": [...]}, "starboard": {...},
//    "cp_range": [min, max]}
// Quads index `points`; their corners go round the cell. Throws std::runtime_error naming the
// file when it is not a surface snapshot.
nlohmann::json surface_cp_json(const SnapshotFile& snapshot);

}  // namespace rollsim::server
