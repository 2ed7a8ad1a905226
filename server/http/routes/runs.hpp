// SPDX-License-Identifier: MIT
// What the routes about runs share, wherever their resource's file is (runs.cpp defines them).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "http/httplib.hpp"
#include "http/openapi_schemas.hpp"
#include "http/problem_details.hpp"
#include "http/request_params.hpp"
#include "http/route_table.hpp"
#include "store/db.hpp"
#include "store/result_store.hpp"
#include "store/study_store.hpp"

namespace rollsim::server {

// The 404 of a route about a run of the path that does not exist.
void require_run(Db& db, const httplib::Request& req);

// The run filters of the query: study_id, state, outcome, branch, and case values as
// param.<case path>[.eq|.ne|.lt|.le|.gt|.ge]=value; each refused naming the parameter.
RunFilter run_filter_of(const httplib::Request& req);

// The query of a collection of runs: the page, the filters run_filter_of reads (study_id unless
// the path names the study).
std::vector<QueryParameter> run_query_parameters(bool study_id);
// The case values param.<case path>[.op]=value, as one parameter of the document.
QueryParameter case_value_parameter();

// Rows as a JSON array, each by its to_json (result_store.hpp has those of the stored rows).
template <class Rows>
nlohmann::json json_array(const Rows& rows) {
  nlohmann::json items = nlohmann::json::array();
  for (const auto& r : rows) items.push_back(to_json(r));
  return items;
}

// {"run_id", `key`: [rows]}, each row of the schema `row`.
nlohmann::json run_rows_schema(const std::string& key, const nlohmann::json& row);

// GET `path`, one run's stored rows as {"run_id", `key`: [rows]}, the rows those of
// rows_of(ResultStore&, run id), of the schema `row`; a 404 for a run that does not exist.
template <class RowsOf>
Route run_rows_route(std::string path,
                     std::string summary,
                     std::string key,
                     const nlohmann::json& row,
                     const RouteContext& context,
                     RowsOf rows_of) {
  return {
      "GET",
      std::move(path),
      std::move(summary),
      {},
      {{"responses", {{"200", oas::json_response("The run's " + key, run_rows_schema(key, row))}}}},
      [context, key, rows_of](const httplib::Request& req, httplib::Response& res) {
        auto d = context.db();
        require_run(*d, req);
        ResultStore results(*d);
        send_json(res, {{"run_id", id_of(req)}, {key, json_array(rows_of(results, id_of(req)))}});
      }};
}

}  // namespace rollsim::server
