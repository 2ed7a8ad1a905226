// SPDX-License-Identifier: MIT
#include "store/steady_solutions.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "io/sha256.hpp"
#include "store/result_store.hpp"

namespace rollsim::server {

std::string steady_solution_path(const std::string& data_dir, std::int64_t run_id) {
  return (std::filesystem::absolute(data_dir) / "runs" / std::to_string(run_id) / "steady.h5")
      .lexically_normal()
      .string();
}

StoredSteady steady_solution_to_start_from(Db& db, const std::string& data_dir, int run_id) {
  const std::string run = "run " + std::to_string(run_id);
  const auto refuse = [&](const std::string& why) { throw std::invalid_argument(run + why); };
  Statement s(db, "SELECT state, case_json FROM runs WHERE id = ?");
  s.bind(1, static_cast<std::int64_t>(run_id));
  if (!s.step()) refuse(" is not a stored run");
  const std::string state = s.text(0);
  const nlohmann::json case_json = nlohmann::json::parse(s.text(1));
  s.reset();
  if (state != "succeeded") refuse(" has not succeeded: it is " + state);
  const std::optional<SteadySolutionRow> row = ResultStore(db).steady_solution(run_id);
  if (!row) refuse(" has no stored steady solution (a level-3 run keeps its steady start)");
  const std::string path = steady_solution_path(data_dir, run_id);
  // The registration is a worker's word; the file the server hands out is its own.
  if (std::filesystem::weakly_canonical(row->path) != std::filesystem::weakly_canonical(path)) {
    refuse("'s steady solution is registered outside this server's data directory");
  }
  if (!std::filesystem::is_regular_file(path)) refuse("'s steady solution file is missing");
  if (io::sha256_file_hex(path) != row->sha256) {
    refuse("'s steady solution file has changed since it was stored (its SHA-256)");
  }
  return {path, row->sha256, case_json.at("grid")};
}

}  // namespace rollsim::server
