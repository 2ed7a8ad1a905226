// SPDX-License-Identifier: MIT
// The event sequence (service.md, REST): every change a watcher cares about is a row whose id
// is the Server-Sent Events `id:`, written in the same transaction as the change itself.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "store/db.hpp"

namespace rollsim::server {

struct Event {
  std::int64_t id = 0;
  double created_at = 0.0;
  std::optional<std::int64_t> study_id;
  std::optional<std::int64_t> run_id;
  std::string type;  // "study.submitted", "run.started", "run.progress", ...
  nlohmann::json data;
};

void append_event(Db& db,
                  std::string_view type,
                  std::optional<std::int64_t> study_id,
                  std::optional<std::int64_t> run_id,
                  const nlohmann::json& data);

// Events with id > after_id, oldest first, at most `limit`; optionally of one study or run.
std::vector<Event> events_after(Db& db,
                                std::int64_t after_id,
                                int limit,
                                std::optional<std::int64_t> study_id = std::nullopt,
                                std::optional<std::int64_t> run_id = std::nullopt);

nlohmann::json to_json(const Event& e);

}  // namespace rollsim::server
