// SPDX-License-Identifier: MIT
#include "http/route_table.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <regex>

#include "http/auth.hpp"
#include "http/http_guard.hpp"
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
  for (const auto& [key, value] : req.params) {
    const bool known = std::find(route.query.begin(), route.query.end(), key) != route.query.end();
    const bool parameter =
        key.rfind("param.", 0) == 0 &&
        std::find(route.query.begin(), route.query.end(), "param.*") != route.query.end();
    if (!known && !parameter) {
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
  json paths = json::object();
  for (const Route& r : routes) {
    json op = {
        {"summary", r.summary},
        {"responses",
         {{"200", {{"description", "OK"}}},
          {"4XX",
           {{"description", "Problem details (RFC 9457)"},
            {"content", {{"application/problem+json", {{"schema", {{"type", "object"}}}}}}}}}}}};
    json parameters = json::array();
    static const std::regex kPathParameter(R"(\{([a-z_]+)\})");
    for (auto p = std::sregex_iterator(r.path.begin(), r.path.end(), kPathParameter);
         p != std::sregex_iterator();
         ++p) {
      parameters.push_back({{"name", (*p)[1].str()},
                            {"in", "path"},
                            {"required", true},
                            {"schema", {{"type", "integer"}}}});
    }
    for (const std::string& q : r.query) {
      parameters.push_back({{"name", q}, {"in", "query"}, {"schema", {{"type", "string"}}}});
    }
    if (!parameters.empty()) op["parameters"] = parameters;
    if (r.writes && !options.token.empty())
      op["security"] = json::array({{{"bearer", json::array()}}});
    std::string method = r.method;
    std::transform(method.begin(), method.end(), method.begin(), ::tolower);
    paths[r.path][method] = op;
  }
  return {{"openapi", "3.1.0"},
          {"info", {{"title", "rollsim study service"}, {"version", ROLLSIM_VERSION}}},
          {"paths", paths},
          {"components",
           {{"securitySchemes", {{"bearer", {{"type", "http"}, {"scheme", "bearer"}}}}}}}};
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
  // Event streams hold their thread: the pool must outnumber them.
  const int threads = options.max_event_streams + 8;
  http.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
}

}  // namespace rollsim::server
