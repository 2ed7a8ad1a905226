// SPDX-License-Identifier: MIT
#include "store/events.hpp"

#include "store/json_or_null.hpp"

namespace rollsim::server {

void append_event(Db& db,
                  std::string_view type,
                  std::optional<std::int64_t> study_id,
                  std::optional<std::int64_t> run_id,
                  const nlohmann::json& data) {
  Statement s(db,
              "INSERT INTO events (created_at, study_id, run_id, type, data_json) "
              "VALUES (?, ?, ?, ?, ?)");
  s.bind(1, now_s()).bind(2, study_id).bind(3, run_id).bind(4, type).bind(5, data.dump());
  s.run();
}

std::vector<Event> events_after(Db& db,
                                std::int64_t after_id,
                                int limit,
                                std::optional<std::int64_t> study_id,
                                std::optional<std::int64_t> run_id) {
  Statement s(db,
              "SELECT id, created_at, study_id, run_id, type, data_json FROM events "
              "WHERE id > ? AND (?2 IS NULL OR study_id = ?2) AND (?3 IS NULL OR run_id = ?3) "
              "ORDER BY id LIMIT ?4");
  s.bind(1, after_id).bind(2, study_id).bind(3, run_id).bind(4, limit);
  std::vector<Event> out;
  while (s.step()) {
    out.push_back({s.int64(0),
                   s.real(1),
                   s.opt_int64(2),
                   s.opt_int64(3),
                   s.text(4),
                   nlohmann::json::parse(s.text(5))});
  }
  return out;
}

nlohmann::json to_json(const Event& e) {
  return {{"id", e.id},
          {"created_at", e.created_at},
          {"study_id", json_or_null(e.study_id)},
          {"run_id", json_or_null(e.run_id)},
          {"type", e.type},
          {"data", e.data}};
}

}  // namespace rollsim::server
