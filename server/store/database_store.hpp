// SPDX-License-Identifier: MIT
// The aerodynamic databases the service has built (schema/migrations/0002_databases.sql): by
// id, each with its level-2 table, its roll damping, the static hysteresis of its sweeps and its
// points; the table is what a study's model.database resolves to.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>

#include "store/db.hpp"

namespace rollsim::server {

// |C_l up - C_l down| above which a database's sweeps are reported as hysteresis (the case
// default of model.hysteresis_tolerance).
inline constexpr double kReportedHysteresisTolerance = 1e-4;

class DatabaseStore {
 public:
  explicit DatabaseStore(Db& db) : db_(db) {}

  // The table of database `id` as model.table holds it; nullopt if there is no such database.
  std::optional<nlohmann::json> table(std::int64_t id);
  // Every database, oldest first: id, run, study, flow, C_lp, roll angles, deflections.
  nlohmann::json list();
  // One database: the summary, its table, damping, hysteresis loops and points.
  std::optional<nlohmann::json> database(std::int64_t id);

 private:
  Db& db_;
};

// The hysteresis loops of a table (dynamics::hysteresis_loops) as JSON; an open end is null.
nlohmann::json hysteresis_json(const nlohmann::json& table, double tolerance);

// The static equilibria of a table at elevon deflection delta_deg (dynamics::static_equilibria)
// as JSON, per branch; an infinite slope (a jump of the outward branch) is null.
nlohmann::json equilibria_json(const nlohmann::json& table, double delta_deg, double tolerance);

}  // namespace rollsim::server
