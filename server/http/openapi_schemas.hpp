// SPDX-License-Identifier: MIT
// The pieces of the OpenAPI document that the routes' declarations are written with: schemas,
// responses, bodies and headers, and the component schemas that several routes answer (the
// resources, problem details, and the study and case formats, from the schema files the server
// embeds).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace rollsim::server::oas {

using json = nlohmann::json;

// The values of the enumerations that the routes both document and check.
extern const std::vector<std::string> kRunStates;
extern const std::vector<std::string> kOutcomeKinds;
extern const std::vector<std::string> kClassifications;
extern const std::vector<std::string> kBranches;

// {"$ref": "#/components/schemas/<name>"}
json ref(const std::string& name);

json integer(std::int64_t minimum, std::optional<std::int64_t> maximum = std::nullopt);
json number();
json text(std::size_t min_length, std::size_t max_length);
json one_of(const std::vector<std::string>& values);
json array(const json& items);
// `schema` or null.
json nullable(json schema);
// An object of `properties`, the `required` ones by name; `closed` refuses other members (what
// the server's request bodies do).
json object(const json& properties, const std::vector<std::string>& required, bool closed);
// A page of a collection: {"items": [item], "next_page_token": string or null}.
json page(const json& item);

// A response with a JSON body, and one with no body.
json json_response(const std::string& description, const json& schema);
json empty_response(const std::string& description);
// A response in problem details (RFC 9457), application/problem+json.
json problem(const std::string& description);
// The required JSON body of a request.
json json_body(const json& schema);
// A header parameter of a request.
json header(const std::string& name,
            const json& schema,
            const std::string& description,
            bool required);

// components.schemas: every name that ref() may take.
json components();

}  // namespace rollsim::server::oas
