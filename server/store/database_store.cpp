// SPDX-License-Identifier: MIT
#include "store/database_store.hpp"

#include <string>

#include "case/case_json.hpp"
#include "dynamics/level2.hpp"
#include "store/result_store.hpp"

namespace rollsim::server {
namespace {

using nlohmann::json;

constexpr const char* kSummaryColumns =
    "d.id, d.run_id, r.study_id, d.alpha_deg, d.mach, d.table_json, d.damping_json, d.path, "
    "d.sha256, d.created_at";

json summary_of(Statement& s) {
  const json table = json::parse(s.text(5));
  return {{"id", s.int64(0)},
          {"run_id", s.int64(1)},
          {"study_id", s.int64(2)},
          {"alpha_deg", s.real(3)},
          {"mach", s.real(4)},
          {"clp", table.at("clp")},
          {"phi_deg", table.at("phi_deg")},
          {"path", s.text(7)},
          {"sha256", s.text(8)},
          {"created_at", s.real(9)}};
}

}  // namespace

std::optional<json> DatabaseStore::table(std::int64_t id) {
  Statement s(db_, "SELECT table_json FROM databases WHERE id = ?");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return json::parse(s.text(0));
}

json DatabaseStore::list() {
  Statement s(db_,
              "SELECT " + std::string(kSummaryColumns) +
                  " FROM databases d JOIN runs r ON r.id = d.run_id ORDER BY d.id");
  json out = json::array();
  while (s.step()) out.push_back(summary_of(s));
  return out;
}

std::optional<json> DatabaseStore::database(std::int64_t id) {
  Statement s(db_,
              "SELECT " + std::string(kSummaryColumns) +
                  " FROM databases d JOIN runs r ON r.id = d.run_id WHERE d.id = ?");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  json out = summary_of(s);
  out["table"] = json::parse(s.text(5));
  out["damping"] = json::parse(s.text(6));
  out["hysteresis_tolerance"] = kReportedHysteresisTolerance;
  out["hysteresis"] = hysteresis_json(out["table"], kReportedHysteresisTolerance);
  json points = json::array();
  for (const DatabasePointRow& p :
       ResultStore(db_).database_points(out["run_id"].get<std::int64_t>())) {
    points.push_back(to_json(p));
  }
  out["points"] = points;
  return out;
}

json hysteresis_json(const json& table, double tolerance) {
  json out = json::array();
  for (const dynamics::HysteresisLoop& loop :
       dynamics::hysteresis_loops(parse_table(table), tolerance)) {
    out.push_back(rollsim::to_json(loop));
  }
  return out;
}

json equilibria_json(const json& table, double delta_deg, double tolerance) {
  json out = json::array();
  for (const dynamics::StaticEquilibrium& e :
       dynamics::static_equilibria(parse_table(table), delta_deg, tolerance)) {
    out.push_back(rollsim::to_json(e));
  }
  return out;
}

}  // namespace rollsim::server
