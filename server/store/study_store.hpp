// SPDX-License-Identifier: MIT
// Studies and runs in the study database: a submission (the study and its expanded runs in one
// transaction, idempotent by key), and the paginated, filtered queries the REST API serves.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "store/db.hpp"
#include "store/study_expander.hpp"

namespace rollsim::server {

struct Submission {
  std::int64_t study_id = 0;
  bool created = false;  // false: the idempotency key named an earlier submission
};

// One condition on a case value of a run: `path` in the resolved case, compared with `value`.
struct ParameterFilter {
  std::string path;  // dotted, e.g. numerics.dissipation.vis4
  std::string op;    // eq | ne | lt | le | gt | ge
  nlohmann::json value;
};

struct RunFilter {
  std::optional<std::int64_t> study_id;
  std::optional<std::string> state;
  std::optional<std::string> outcome;  // the classification at the end of the run
  std::optional<std::string> branch;   // the branch at the end of the run
  std::vector<ParameterFilter> parameters;
};

struct OutcomeFilter {
  RunFilter run;                              // which runs
  std::optional<std::string> kind;            // hold | end
  std::optional<std::string> classification;  // of the outcome itself
  std::optional<std::string> branch;
};

// A page of results and the token of the next (empty at the end).
struct Page {
  nlohmann::json items = nlohmann::json::array();
  std::string next_page_token;
};

struct PageRequest {
  int page_size = 50;
  std::int64_t after_id = 0;  // from a page token
};

class StudyStore {
 public:
  explicit StudyStore(Db& db) : db_(db) {}

  Submission submit(const Study& study,
                    const std::optional<std::string>& idempotency_key,
                    int max_attempts);

  std::optional<nlohmann::json> study(std::int64_t id);
  Page studies(const PageRequest& page);
  // The run with its resolved case and attempts.
  std::optional<nlohmann::json> run(std::int64_t id);
  Page runs(const RunFilter& filter, const PageRequest& page);
  Page outcomes(const OutcomeFilter& filter, const PageRequest& page);
  // The resolved case of a run, as stored.
  std::optional<std::string> case_json(std::int64_t run_id);

 private:
  nlohmann::json study_row(std::int64_t id);
  Db& db_;
};

// Throws std::invalid_argument for an operator or a path that is not a dotted name, and for a
// value that is no finite number where one is needed (lt, le, gt, ge compare numbers).
void check(const ParameterFilter& f);

}  // namespace rollsim::server
