// SPDX-License-Identifier: MIT
// What the page and a client ask first: whether the server lives, the API's description, and
// the study files that come with rollsim.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "http/openapi_schemas.hpp"
#include "http/problem_details.hpp"
#include "http/routes/routes.hpp"

namespace rollsim::server {
namespace {

using json = nlohmann::json;

json bundled_studies(const std::string& studies_dir) {
  json items = json::array();
  if (studies_dir.empty() || !std::filesystem::is_directory(studies_dir)) {
    return {{"studies", items}};
  }
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(studies_dir)) {
    if (entry.is_regular_file() && entry.path().extension() == ".json") {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    std::ifstream in(f);
    std::stringstream text;
    text << in.rdbuf();
    const json document = json::parse(text.str(), nullptr, false);
    if (document.is_discarded()) continue;
    items.push_back({{"file", f.filename().string()}, {"document", document}});
  }
  return {{"studies", items}};
}

}  // namespace

void add_page_routes(RouteTable& routes, const RouteContext& context) {
  routes.push_back({"GET",
                    "/api/health",
                    "Liveness and the schema version",
                    {},
                    {{"responses", {{"200", oas::json_response("Alive", oas::ref("Health"))}}}},
                    [context](const httplib::Request&, httplib::Response& res) {
                      auto d = context.db();
                      Statement s(*d, "PRAGMA user_version");
                      s.step();
                      send_json(res, {{"status", "ok"}, {"schema_version", s.int64(0)}});
                    }});
  // The table as a whole, routes added after this one too: it is complete before any request.
  routes.push_back(
      {"GET",
       "/api/openapi.json",
       "This API's OpenAPI 3.1 description",
       {},
       {{"responses", {{"200", oas::json_response("This document", {{"type", "object"}})}}}},
       [&routes, context](const httplib::Request&, httplib::Response& res) {
         send_json(res, openapi(routes, context.options));
       }});
  routes.push_back(
      {"GET",
       "/api/bundled-studies",
       "The study files that come with rollsim",
       {},
       {{"responses",
         {{"200",
           oas::json_response(
               "The files, by name",
               oas::object({{"studies",
                             oas::array(oas::object({{"file", {{"type", "string"}}},
                                                     {"document", oas::ref("StudyDocument")}},
                                                    {"file", "document"},
                                                    true))}},
                           {"studies"},
                           true))}}}},
       [context](const httplib::Request&, httplib::Response& res) {
         send_json(res, bundled_studies(context.options.studies_dir));
       }});
}

}  // namespace rollsim::server
