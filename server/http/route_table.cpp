// SPDX-License-Identifier: MIT
#include "http/route_table.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <string_view>

#include "http/auth.hpp"
#include "http/http_guard.hpp"
#include "http/openapi_schemas.hpp"
#include "http/problem_details.hpp"

namespace rollsim::server {
namespace {

using json = nlohmann::json;

// The pattern httplib matches for an OpenAPI path template.
std::string pattern_of(const std::string& path) {
  return std::regex_replace(path, std::regex(R"(\{[a-z_]+\})"), R"((\d+))");
}

// Refuses query parameters the route does not know, so that a misspelt filter is not silently
// ignored (it would return more than was asked for).
void check_query(const httplib::Request& req, const Route& route) {
  const auto declared = [&route](std::string_view name) {
    return std::any_of(route.query.begin(), route.query.end(), [name](const QueryParameter& q) {
      return q.name == name;
    });
  };
  for (const auto& [key, value] : req.params) {
    const bool parameter = key.rfind("param.", 0) == 0 && declared("param");
    if (!declared(key) && !parameter) {
      throw ApiError(400,
                     "Unknown query parameter",
                     "'" + key + "' is not a parameter of " + route.method + " " + route.path,
                     {{key, "unknown query parameter"}});
    }
  }
}

// Reads the whole request body, keeping its first `limit` bytes in `body`; false if there were
// more. A multipart body is read as such (httplib insists) and kept as nothing.
bool read_body(const httplib::Request& req,
               const httplib::Response& res,
               const httplib::ContentReader& read,
               std::size_t limit,
               std::string& body) {
  bool fits = true;
  const auto keep = [&](const char* data, std::size_t size) {
    fits = fits && body.size() + size <= limit;
    if (fits) body.append(data, size);
    return true;
  };
  const bool complete = req.is_multipart_form_data()
                            ? read([](const httplib::MultipartFormData&) { return true; }, keep)
                            : read(keep);
  if (!complete) {
    // httplib has set 413 when the body is beyond even the uploads' limit.
    throw res.status == 413
        ? ApiError(413, "Payload too large", "the request body is too large")
        : ApiError(400, "Incomplete body", "the request body could not be read to its end");
  }
  return fits;
}

// Before the page's files and the routes, and before any body is read: a refused request's
// answer says Connection: close, since the body it may still send would be read as the next
// request (httplib itself keeps the connection until its read time-out).
httplib::Server::HandlerResponse guard(const httplib::Request& req,
                                       httplib::Response& res,
                                       std::uint64_t upload_limit) {
  try {
    require_path(req.path);
    for (const auto& [key, value] : req.params) {
      require_utf8(key, "query");
      require_utf8(value, key);
    }
    for (const auto& [name, value] : req.headers) {
      require_utf8(name, "header");
      require_utf8(value, name);
    }
    if (req.has_header("Content-Length")) {
      if (req.has_header("Transfer-Encoding")) {
        throw ApiError(400,
                       "Invalid header",
                       "Content-Length and Transfer-Encoding together are ambiguous",
                       {{"Content-Length", "with Transfer-Encoding"}});
      }
      std::vector<std::string> lengths;
      for (std::size_t n = 0; n < req.get_header_value_count("Content-Length"); ++n) {
        lengths.push_back(req.get_header_value("Content-Length", n));
      }
      content_length(lengths, upload_limit);
    }
    return httplib::Server::HandlerResponse::Unhandled;
  } catch (const ApiError& e) {
    res.set_header("Connection", "close");
    send_problem(res, e);
    return httplib::Server::HandlerResponse::Handled;
  }
}

}  // namespace

json openapi(const RouteTable& routes, const ServerOptions& options) {
  const bool token = !options.token.empty();
  json paths = json::object();
  for (const Route& r : routes) {
    json op = r.openapi;
    op["summary"] = r.summary;
    std::string method = r.method;
    std::transform(method.begin(), method.end(), method.begin(), ::tolower);
    // A name for a generated client's method: get_runs_id_history.
    std::string id = method + std::regex_replace(r.path.substr(4), std::regex(R"([/{}.-]+)"), "_");
    if (id.back() == '_') id.pop_back();
    op["operationId"] = id;
    json parameters = json::array();
    static const std::regex kPathParameter(R"(\{([a-z_]+)\})");
    for (auto p = std::sregex_iterator(r.path.begin(), r.path.end(), kPathParameter);
         p != std::sregex_iterator();
         ++p) {
      const std::string name = (*p)[1].str();
      parameters.push_back({{"name", name},
                            {"in", "path"},
                            {"required", true},
                            {"schema", oas::integer(name == "id" ? 1 : 0)}});
    }
    for (const QueryParameter& q : r.query) {
      json parameter = {{"name", q.name}, {"in", "query"}, {"schema", q.schema}};
      if (!q.description.empty()) parameter["description"] = q.description;
      if (q.name == "param") {
        // The family param.<case path>[.op]=value as one object parameter whose members are the
        // query's parameters (form, exploded): OpenAPI 3.1's way to say "these names", which
        // validators check (propertyNames) and generators take as a map of strings.
        parameter["style"] = "form";
        parameter["explode"] = true;
      }
      parameters.push_back(parameter);
    }
    for (const json& p : r.openapi.value("parameters", json::array())) parameters.push_back(p);
    if (!parameters.empty()) op["parameters"] = parameters;
    json& responses = op["responses"];
    const auto add = [&responses](const std::string& status, const json& response) {
      if (!responses.contains(status)) responses[status] = response;
    };
    add("400",
        oas::problem("Refused: a query parameter that is unknown or out of range, text that is "
                     "not UTF-8, a bad Content-Length"));
    if (r.path.find('{') != std::string::npos) add("404", oas::problem("No such resource"));
    add("413", oas::problem("The body or its Content-Length is beyond the server's limit"));
    add("500", oas::problem("An unexpected failure, logged with the answer's request_id"));
    // The connection bounds of bounded_server answer these before any route is chosen.
    add("408",
        oas::problem("The request's headers or body came too slowly (--header-timeout, "
                     "--read-timeout)"));
    add("429",
        oas::problem("Too many connections from this address "
                     "(--max-connections-per-client); Retry-After: 1"));
    add("503", oas::problem("Too many connections in all (--max-connections); Retry-After: 1"));
    if (r.writes && token) {
      json unauthorized = oas::problem("The bearer token is missing or wrong");
      unauthorized["headers"] = {
          {"WWW-Authenticate", {{"schema", {{"type", "string"}, {"const", "Bearer"}}}}}};
      add("401", unauthorized);
      op["security"] = json::array({{{"bearer", json::array()}}});
    } else {
      op["security"] = json::array();
    }
    paths[r.path][method] = op;
  }
  return {{"openapi", "3.1.0"},
          {"info", {{"title", "rollsim study service"}, {"version", ROLLSIM_VERSION}}},
          {"paths", paths},
          {"components",
           {{"schemas", oas::components()},
            {"securitySchemes", {{"bearer", {{"type", "http"}, {"scheme", "bearer"}}}}}}}};
}

void serve(httplib::Server& http, const RouteTable& routes, const ServerOptions& options) {
  for (const Route& route : routes) {
    const auto admit = [&options, route](const httplib::Request& req, httplib::Response& res) {
      if (route.writes) require_bearer(req, res, options.token);
      check_query(req, route);
    };
    const std::string pattern = pattern_of(route.path);
    if (route.method == "GET") {
      http.Get(pattern, [admit, route](const httplib::Request& req, httplib::Response& res) {
        admit(req, res);
        route.handler(req, res);
      });
    } else if (route.upload) {
      // A request refused before the route reads its body still has the body read (and
      // dropped): the client sends it all before it reads the answer, and would otherwise
      // find the connection reset instead of the answer.
      http.Put(
          pattern,
          [admit, route](const httplib::Request& req,
                         httplib::Response& res,
                         const httplib::ContentReader& read) {
            bool body_read = false;
            const httplib::ContentReader tracked(
                [&](httplib::ContentReceiver receiver) {
                  body_read = true;
                  return read(std::move(receiver));
                },
                [&](httplib::MultipartContentHeader header, httplib::ContentReceiver receiver) {
                  body_read = true;
                  return read(std::move(header), std::move(receiver));
                });
            try {
              admit(req, res);
              route.upload(req, res, tracked);
            } catch (...) {
              std::string dropped;
              if (!body_read) read_body(req, res, read, 0, dropped);
              throw;
            }
          });
    } else {
      // httplib's one body limit is the uploads'; here the body is kept up to body_limit and
      // the rest read and dropped, so that an oversized body costs no memory and still gets
      // its 413.
      http.Post(pattern,
                [&options, admit, route](const httplib::Request& req,
                                         httplib::Response& res,
                                         const httplib::ContentReader& read) {
                  httplib::Request with_body = req;
                  const bool fits = read_body(req, res, read, options.body_limit, with_body.body);
                  admit(with_body, res);
                  if (!fits) {
                    throw ApiError(413,
                                   "Payload too large",
                                   "a request body may have at most " +
                                       std::to_string(options.body_limit) + " bytes");
                  }
                  require_utf8(with_body.body, "body");
                  route.handler(with_body, res);
                });
    }
  }
  http.set_pre_routing_handler(
      [limit = options.checkpoint_limit](const httplib::Request& req, httplib::Response& res) {
        return guard(req, res, limit);
      });
  // Whatever a handler throws ends as problem details; an unexpected failure is a 500 whose
  // request id is in the log with the message.
  const auto internal_errors = std::make_shared<std::atomic<std::int64_t>>(0);
  http.set_exception_handler([internal_errors](const httplib::Request& req,
                                               httplib::Response& res,
                                               std::exception_ptr ep) {
    const auto internal = [&](const std::string& what) {
      const std::int64_t id = ++*internal_errors;
      std::fprintf(stderr,
                   "server: request %lld (%s %s) failed: %s\n",
                   static_cast<long long>(id),
                   req.method.c_str(),
                   dump_text(json(req.path)).c_str(),
                   what.c_str());
      send_problem(res, ApiError(500, "Internal error", what), id);
    };
    try {
      std::rethrow_exception(ep);
    } catch (const ApiError& e) {
      send_problem(res, e);
    } catch (const std::exception& e) {
      internal(e.what());
    } catch (...) {
      internal("an exception that is not a std::exception");
    }
  });
  http.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty() || req.path.rfind("/api/", 0) != 0) return;
    if (res.status == 404) {
      send_problem(res, ApiError(404, "Not found", "no such resource"));
    } else if (res.status == 413) {
      send_problem(res, ApiError(413, "Payload too large", "the request body is too large"));
    }
  });
  // The page: plain files over the API (web/).
  if (!options.web_dir.empty() && std::filesystem::is_directory(options.web_dir)) {
    http.set_mount_point("/", options.web_dir);
  }
  http.set_payload_max_length(options.checkpoint_limit);
}

}  // namespace rollsim::server
