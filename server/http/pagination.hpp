// SPDX-License-Identifier: MIT
// Collections by page: page_size (50 unless given, at most 1000) and page_token in the query,
// {"items", "next_page_token"} in the answer, the token null on the last page.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "http/httplib.hpp"
#include "http/route_table.hpp"
#include "store/study_store.hpp"

namespace rollsim::server {

PageRequest page_of(const httplib::Request& req);

// page_size and page_token, as page_of reads them.
std::vector<QueryParameter> page_parameters();

nlohmann::json page_json(const Page& p);

}  // namespace rollsim::server
