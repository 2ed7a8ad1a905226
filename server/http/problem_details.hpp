// SPDX-License-Identifier: MIT
// What a route answers: JSON, and for an error RFC 9457 problem details. Handlers throw
// ApiError; the route table's exception handler turns it into the answer, in one place.
// Validation errors name the offending JSON paths (or query parameters, or headers).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "http/httplib.hpp"
#include "store/study_expander.hpp"

namespace rollsim::server {

struct ApiError : std::runtime_error {
  ApiError(int status,
           std::string title,
           std::string detail,
           std::vector<FieldProblem> problems = {})
      : std::runtime_error(detail),
        status(status),
        title(std::move(title)),
        problems(std::move(problems)) {}

  int status;
  std::string title;
  std::vector<FieldProblem> problems;
};

// Serialising cannot throw: invalid UTF-8 (which the guard keeps out of requests) would be
// replaced rather than end the request, or the process when it happens in the error handler.
std::string dump_text(const nlohmann::json& body);

void send_json(httplib::Response& res, const nlohmann::json& body, int status = 200);

// `request_id` > 0 numbers an internal error, as the log names it.
void send_problem(httplib::Response& res, const ApiError& e, std::int64_t request_id = 0);

}  // namespace rollsim::server
