// SPDX-License-Identifier: MIT
// What the routes about runs share, wherever their resource's file is (runs.cpp defines them).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "http/httplib.hpp"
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

// Rows as a JSON array, each by its to_json (result_store.hpp has those of the stored rows).
template <class Rows>
nlohmann::json json_array(const Rows& rows) {
  nlohmann::json items = nlohmann::json::array();
  for (const auto& r : rows) items.push_back(to_json(r));
  return items;
}

// GET `path`, one run's stored rows as {"run_id", `key`: [rows]}, the rows those of
// rows_of(ResultStore&, run id); a 404 for a run that does not exist.
template <class RowsOf>
Route run_rows_route(std::string path,
                     std::string summary,
                     std::string key,
                     const RouteContext& context,
                     RowsOf rows_of) {
  return {
      "GET",
      std::move(path),
      std::move(summary),
      {},
      [context, key, rows_of](const httplib::Request& req, httplib::Response& res) {
        auto d = context.db();
        require_run(*d, req);
        ResultStore results(*d);
        send_json(res, {{"run_id", id_of(req)}, {key, json_array(rows_of(results, id_of(req)))}});
      }};
}

}  // namespace rollsim::server
