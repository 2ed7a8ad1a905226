// SPDX-License-Identifier: MIT
// The aerodynamic databases that database runs build: their tables, static equilibria and a
// database run's points so far.
#include <optional>

#include "http/openapi_schemas.hpp"
#include "http/problem_details.hpp"
#include "http/request_params.hpp"
#include "http/routes/routes.hpp"
#include "http/routes/runs.hpp"
#include "store/database_store.hpp"
#include "store/result_store.hpp"

namespace rollsim::server {

void add_database_routes(RouteTable& routes, const RouteContext& context) {
  using json = nlohmann::json;
  const auto database_of = [](Db& d, const httplib::Request& req) {
    std::optional<json> database = DatabaseStore(d).database(id_of(req));
    if (!database) throw ApiError(404, "Not found", "no database " + req.matches[1].str());
    return *database;
  };
  routes.push_back(
      {"GET",
       "/api/databases",
       "The aerodynamic databases that database runs have built, oldest first",
       {},
       {{"responses",
         {{"200",
           oas::json_response("The databases",
                              oas::object({{"databases", oas::array(oas::ref("DatabaseSummary"))}},
                                          {"databases"},
                                          true))}}}},
       [context](const httplib::Request&, httplib::Response& res) {
         auto d = context.db();
         send_json(res, {{"databases", DatabaseStore(*d).list()}});
       }});
  routes.push_back(
      {"GET",
       "/api/databases/{id}",
       "One database: its level-2 table (a case's model.table; a study names it by "
       "model.database), roll damping, the static hysteresis of its sweeps and its points",
       {},
       {{"responses", {{"200", oas::json_response("The database", oas::ref("Database"))}}}},
       [context, database_of](const httplib::Request& req, httplib::Response& res) {
         auto d = context.db();
         send_json(res, database_of(*d, req));
       }});
  routes.push_back(
      {"GET",
       "/api/databases/{id}/equilibria",
       "The static roll equilibria of the database's table at the elevon deflection delta_deg "
       "(default 0): the zeros of C_l + C_ldelta delta on the up, down and outward branches, with "
       "their slopes and stability",
       {{"delta_deg",
         {{"type", "number"}, {"minimum", -10}, {"maximum", 10}, {"default", 0}},
         "The elevon deflection [deg]"},
        {"tolerance",
         {{"type", "number"}, {"minimum", 0}, {"default", kReportedHysteresisTolerance}},
         "The tolerance of the hysteresis loops and equilibria, as GET /api/databases/{id} "
         "reports them unless given"}},
       {{"responses",
         {{"200",
           oas::json_response(
               "The equilibria and hysteresis",
               oas::object({{"database", oas::integer(1)},
                            {"delta_deg", oas::number()},
                            {"tolerance", oas::number()},
                            {"hysteresis", oas::array({{"type", "object"}})},
                            {"equilibria", oas::array({{"type", "object"}})}},
                           {"database", "delta_deg", "tolerance", "hysteresis", "equilibria"},
                           true))}}}},
       [context, database_of](const httplib::Request& req, httplib::Response& res) {
         auto d = context.db();
         const json database = database_of(*d, req);
         const double delta = number_param(req, "delta_deg").value_or(0.0);
         const double tolerance =
             number_param(req, "tolerance").value_or(kReportedHysteresisTolerance);
         if (delta < -10.0 || delta > 10.0) {
           throw ApiError(400,
                          "Invalid query parameter",
                          "delta_deg must be in [-10, 10]",
                          {{"delta_deg", "out of range"}});
         }
         if (tolerance < 0.0) {
           throw ApiError(400,
                          "Invalid query parameter",
                          "tolerance must be >= 0",
                          {{"tolerance", "out of range"}});
         }
         send_json(res,
                   {{"database", id_of(req)},
                    {"delta_deg", delta},
                    {"tolerance", tolerance},
                    {"hysteresis", hysteresis_json(database["table"], tolerance)},
                    {"equilibria", equilibria_json(database["table"], delta, tolerance)}});
       }});
  routes.push_back(
      run_rows_route("/api/runs/{id}/points",
                     "A database run's steady points so far, in the order computed",
                     "points",
                     oas::ref("DatabasePoint"),
                     context,
                     [](ResultStore& r, std::int64_t id) { return r.database_points(id); }));
}

}  // namespace rollsim::server
