// SPDX-License-Identifier: MIT
// The one route table: the file of each resource (http/routes/) adds its routes to it, and the
// table both serves them and writes /api/openapi.json, so that the document lists exactly the
// routes that exist.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "http/httplib.hpp"
#include "http/server_options.hpp"
#include "store/db.hpp"
#include "store/job_queue.hpp"

namespace rollsim::server {

// A query parameter: its name and JSON Schema for the document. The one named "param" stands
// for the family param.<case path>[.op] (see openapi()).
struct QueryParameter {
  std::string name;
  nlohmann::json schema;
  std::string description;
};

// A route as the table holds it: the OpenAPI path template, its documentation and its handler.
struct Route {
  std::string method;  // GET | POST | PUT (an upload)
  std::string path;    // OpenAPI template, e.g. /api/runs/{id}
  std::string summary;
  std::vector<QueryParameter> query;  // query parameters it accepts
  // The rest of its OpenAPI operation: "responses" (those of its own: the table adds the ones
  // every route may give), and "requestBody" and header "parameters" when it reads them.
  nlohmann::json openapi;
  std::function<void(const httplib::Request&, httplib::Response&)> handler;
  bool writes = false;  // needs the bearer token when one is set
  // Instead of `handler`, for a PUT whose body is a file: it reads the body itself, up to
  // options.checkpoint_limit; every other body must fit options.body_limit.
  std::function<void(const httplib::Request&, httplib::Response&, const httplib::ContentReader&)>
      upload = nullptr;
};

using RouteTable = std::vector<Route>;

// What the routes share: the server's options, a database connection of its own for each
// request (one Db per thread), and whether the server is stopping (an event stream then ends).
struct RouteContext {
  const ServerOptions& options;
  const std::atomic<bool>& stopping;

  std::unique_ptr<Db> db() const { return std::make_unique<Db>(options.db); }
  QueueSettings queue() const { return {options.lease_s, options.max_attempts}; }
};

// The OpenAPI 3.1 description of `routes`: every operation names its security (the bearer
// scheme for writes when there is a token, none otherwise) and has, besides its own responses,
// those the table gives any request (400, 413, 500; 401 when it needs the token; 404 when its
// path has an id).
nlohmann::json openapi(const RouteTable& routes, const ServerOptions& options);

// Serves `routes` on `http`, each behind the checks every request passes (valid text, a sane
// Content-Length, the token for writes, known query parameters, the body limit), with every
// exception of a handler turned into problem details, and the page's files at /.
void serve(httplib::Server& http, const RouteTable& routes, const ServerOptions& options);

}  // namespace rollsim::server
