// SPDX-License-Identifier: MIT
#include "io/database_points_csv.hpp"

#include <charconv>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <utility>

#include "io/atomic_file.hpp"

namespace rollsim::io {
namespace {

// std::to_chars without a precision gives the shortest text that reads back exactly.
std::string number(double value) {
  char text[32];
  return {text, std::to_chars(text, text + sizeof text, value).ptr};
}

std::string optional_number(const std::optional<double>& x) { return x ? number(*x) : ""; }

const std::pair<const char*, flow::BreakdownCriteria flow::DatabasePoint::*> kSides[] = {
    {"port", &flow::DatabasePoint::breakdown_port},
    {"starboard", &flow::DatabasePoint::breakdown_starboard}};

}  // namespace

std::string database_points_csv_header() {
  std::string header =
      "sweep,delta_deg,phi_deg,CL,CD,CY,Cl,Cm,Cn,cycles,residual_drop_orders,converged,"
      "breakdown_port_x,breakdown_starboard_x";
  for (const auto& [side, criteria] : kSides) {
    for (const flow::BreakdownCriterion& c : flow::kBreakdownCriteria) {
      header += std::string(",") + side + "_" + c.name;
    }
  }
  return header;
}

std::string database_points_csv_row(const flow::DatabasePoint& p) {
  const flow::ForceCoefficients& f = p.forces;
  std::string row = std::string(p.up ? "up" : "down");
  for (double x : {p.delta_deg, p.phi_deg, f.CL, f.CD, f.CY, f.Cl(), f.Cm(), f.Cn()}) {
    row += "," + number(x);
  }
  row += "," + std::to_string(p.cycles) + "," + number(p.residual_drop_orders) + "," +
         (p.converged ? "1" : "0");
  row += "," + optional_number(p.breakdown_port.reversed_flow_x) + "," +
         optional_number(p.breakdown_starboard.reversed_flow_x);
  for (const auto& [side, criteria] : kSides) {
    for (const flow::BreakdownCriterion& c : flow::kBreakdownCriteria) {
      row += "," + optional_number((p.*criteria).*c.x);
    }
  }
  return row;
}

void write_database_points_csv(const std::string& path,
                               const std::vector<flow::DatabasePoint>& points) {
  write_atomically(path, [&](const std::string& tmp) {
    std::ofstream csv(tmp, std::ios::binary | std::ios::trunc);
    csv << database_points_csv_header() << '\n';
    for (const flow::DatabasePoint& p : points) csv << database_points_csv_row(p) << '\n';
    csv.close();
    if (!csv) throw std::runtime_error(path + ": cannot write");
  });
}

}  // namespace rollsim::io
