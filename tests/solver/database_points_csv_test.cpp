// SPDX-License-Identifier: MIT
// points.csv of a database: the layout scripts/plot_database.py and scripts/continuation.py
// share, every breakdown criterion of a point in its own column, none as an empty field.
#include "io/database_points_csv.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include "scratch_files.hpp"

namespace rollsim::io {
namespace {

flow::DatabasePoint plain_point() {
  flow::DatabasePoint p;
  p.up = false;
  p.delta_deg = 5.0;
  p.phi_deg = -12.5;
  p.forces.CL = 0.75;
  p.forces.CD = 0.25;
  p.forces.CY = -0.001;
  p.forces.moment = {-0.0625, 0.5, 0.125};
  p.cycles = 283;
  p.residual_drop_orders = 4.5;
  p.converged = true;
  p.breakdown_port = {0.5, 0.25, std::nullopt, 0.625};
  p.breakdown_starboard = {std::nullopt, 0.875, 0.375, std::nullopt};
  return p;
}

TEST(DatabasePointsCsv, HeaderIsTheContinuationsLayout) {
  EXPECT_EQ(database_points_csv_header(),
            "sweep,delta_deg,phi_deg,CL,CD,CY,Cl,Cm,Cn,cycles,residual_drop_orders,converged,"
            "breakdown_port_x,breakdown_starboard_x,port_reversed_flow_x,port_deceleration_x,"
            "port_total_pressure_x,port_helicity_x,starboard_reversed_flow_x,"
            "starboard_deceleration_x,starboard_total_pressure_x,starboard_helicity_x");
}

TEST(DatabasePointsCsv, EveryCriterionHasItsColumnAndNoneIsAnEmptyField) {
  const flow::DatabasePoint p = plain_point();
  EXPECT_EQ(database_points_csv_row(p),
            "down,5,-12.5,0.75,0.25,-0.001,-0.0625,0.5,0.125,283,4.5,1,0.5,,"
            "0.5,0.25,,0.625,,0.875,0.375,");
  const std::vector<std::string> header = testing::split_csv_row(database_points_csv_header());
  const std::vector<std::string> row = testing::split_csv_row(database_points_csv_row(p));
  ASSERT_EQ(row.size(), header.size());
  // The primary columns repeat the reversed-flow criterion of each side.
  for (const char* side : {"port", "starboard"}) {
    const auto column = [&](const std::string& name) {
      return row[std::find(header.begin(), header.end(), name) - header.begin()];
    };
    EXPECT_EQ(column(std::string("breakdown_") + side + "_x"),
              column(std::string(side) + "_reversed_flow_x"))
        << side;
  }
}

TEST(DatabasePointsCsv, FileIsTheHeaderAndOneRowPerPoint) {
  const testing::ScratchDirectory dir;
  const flow::DatabasePoint p = plain_point();
  flow::DatabasePoint none = p;
  none.breakdown_port = {};
  none.breakdown_starboard = {};
  write_database_points_csv(dir.file("points.csv"), {p, none});
  std::ifstream in(dir.file("points.csv"));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], database_points_csv_header());
  EXPECT_EQ(lines[1], database_points_csv_row(p));
  EXPECT_EQ(lines[2], "down,5,-12.5,0.75,0.25,-0.001,-0.0625,0.5,0.125,283,4.5,1,,,,,,,,,,");
}

}  // namespace
}  // namespace rollsim::io
