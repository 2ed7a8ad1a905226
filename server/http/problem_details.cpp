// SPDX-License-Identifier: MIT
#include "http/problem_details.hpp"

namespace rollsim::server {

using json = nlohmann::json;

std::string dump_text(const json& body) {
  return body.dump(-1, ' ', false, json::error_handler_t::replace);
}

void send_json(httplib::Response& res, const json& body, int status) {
  res.status = status;
  res.set_content(dump_text(body), "application/json");
}

void send_problem(httplib::Response& res, const ApiError& e, std::int64_t request_id) {
  json body = {
      {"type", "about:blank"}, {"title", e.title}, {"status", e.status}, {"detail", e.what()}};
  if (!e.problems.empty()) {
    json problems = json::array();
    for (const FieldProblem& p : e.problems) {
      problems.push_back({{"path", p.path}, {"detail", p.detail}});
    }
    body["errors"] = problems;
  }
  if (request_id > 0) body["request_id"] = request_id;
  res.status = e.status;
  res.set_content(dump_text(body), "application/problem+json");
}

}  // namespace rollsim::server
