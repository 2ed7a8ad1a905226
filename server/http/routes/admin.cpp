// SPDX-License-Identifier: MIT
// The online backup of the study database, into DATA/backups/: the one directory where a request
// may have the server write a copy, and a name there that is new.
#include <algorithm>
#include <cctype>
#include <filesystem>

#include "http/json_body.hpp"
#include "http/openapi_schemas.hpp"
#include "http/problem_details.hpp"
#include "http/routes/routes.hpp"
#include "http/server_files.hpp"
#include "store/backup.hpp"

namespace rollsim::server {
namespace {

using json = nlohmann::json;

// Letters, digits, '.', '_' and '-', not beginning with '.': no directory, no hidden file.
bool is_plain_file_name(const std::string& name) {
  return name.front() != '.' && std::all_of(name.begin(), name.end(), [](char c) {
           return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-';
         });
}

}  // namespace

void add_admin_routes(RouteTable& routes, const RouteContext& context) {
  routes.push_back(
      {"POST",
       "/api/admin/backup",
       "Copy the study database while the server runs (SQLite's online backup, consistent) to "
       "DATA/backups/<file>: {\"file\": a new file name} -> 201 {file, path, bytes}; 409 if the "
       "file exists",
       {},
       {{"requestBody",
         oas::json_body(oas::object({{"file",
                                      [] {
                                        json file = oas::text(1, 200);
                                        file["pattern"] = "^[A-Za-z0-9_-][A-Za-z0-9._-]*$";
                                        return file;
                                      }()}},
                                    {"file"},
                                    true))},
        {"responses",
         {{"201",
           oas::json_response("The copy, written",
                              oas::object({{"file", {{"type", "string"}}},
                                           {"path", {{"type", "string"}}},
                                           {"bytes", oas::integer(0)}},
                                          {"file", "path", "bytes"},
                                          true))},
          {"409", oas::problem("DATA/backups/<file> exists")},
          {"422", oas::problem("Not a body of one plain file name")}}}},
       [context](const httplib::Request& req, httplib::Response& res) {
         const std::string file = string_member(body_object(req, {"file"}), "file", 200);
         if (!is_plain_file_name(file)) {
           throw ApiError(422,
                          "Invalid body",
                          "file: a file name in DATA/backups (letters, digits, '.', '_' and '-', "
                          "not beginning with '.'), not a path",
                          {{"file", "not a plain file name"}});
         }
         const std::filesystem::path dir =
             std::filesystem::absolute(context.options.data) / "backups";
         make_directories(dir);
         const std::string path = (dir / file).string();
         auto d = context.db();
         try {
           const std::int64_t bytes = backup_database(*d, path);
           send_json(res, {{"file", file}, {"path", path}, {"bytes", bytes}}, 201);
         } catch (const BackupTargetExists& e) {
           throw ApiError(
               409, "Backup exists", std::string("file: ") + e.what(), {{"file", "exists"}});
         }
       },
       true});
}

}  // namespace rollsim::server
