// SPDX-License-Identifier: MIT
// The steady points of an aerodynamic database (flow::DatabasePoint) as points.csv, the file
// scripts/plot_database.py reads and scripts/continuation.py writes in the same layout. Numbers
// are the shortest text that reads back as the same double; an empty field: no breakdown over
// the wing.
//
//   sweep,delta_deg,phi_deg,CL,CD,CY,Cl,Cm,Cn,cycles,residual_drop_orders,converged,
//   breakdown_port_x,breakdown_starboard_x (the primary criterion),
//   port_<criterion>,... starboard_<criterion>,... (each of flow::kBreakdownCriteria)
#pragma once

#include <string>
#include <vector>

#include "flow/aero_database.hpp"

namespace rollsim::io {

// The header line and one row, both without the line end.
std::string database_points_csv_header();
std::string database_points_csv_row(const flow::DatabasePoint& point);

// The header and every row, written atomically (temporary file, fsync, rename); throws
// std::runtime_error naming the file if it cannot be written.
void write_database_points_csv(const std::string& path,
                               const std::vector<flow::DatabasePoint>& points);

}  // namespace rollsim::io
