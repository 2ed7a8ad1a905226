// SPDX-License-Identifier: MIT
// What runs produce, in the study database: history rows, registered checkpoints, progress,
// equilibrium outcomes, and the queries over them. A worker's writes are fenced by its lease;
// the history rows and the registration of a checkpoint go in one transaction, so the stored
// history never runs ahead of what a resumed run can reproduce without also being discardable.
#pragma once

#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "flow/aero_database.hpp"
#include "flow/simulation_state.hpp"
#include "store/db.hpp"
#include "store/job_queue.hpp"

namespace rollsim::server {

struct CheckpointRow {
  int step = 0;
  double tau = 0.0;
  std::string path;
  std::string sha256;
  std::int64_t bytes = 0;
  double created_at = 0.0;
};

// A run's steady start as a solution file (steady.restart_from names it by the run's id).
struct SteadySolutionRow {
  std::string path;
  std::string sha256;
  std::int64_t bytes = 0;
  double created_at = 0.0;
};

struct OutcomeRow {
  std::string kind;  // "hold" | "end"
  std::optional<int> segment;
  double tau_start = 0.0;
  double tau_end = 0.0;
  double delta_deg = 0.0;
  std::string classification;
  std::string branch;
  std::optional<double> phi_eq_deg;
  std::optional<double> breakdown_port_x;
  std::optional<double> breakdown_starboard_x;
  nlohmann::json figures = nlohmann::json::object();
  std::string rule;
};

// A steady point of a database run (flow::DatabasePoint as the store keeps it).
struct DatabasePointRow {
  int item = 0;       // 1, 2, ... in the order computed
  std::string sweep;  // "up" | "down"
  double delta_deg = 0.0;
  double phi_deg = 0.0;
  double CL = 0.0;
  double CD = 0.0;
  double CY = 0.0;  // wind axes
  double Cl = 0.0;
  double Cm = 0.0;
  double Cn = 0.0;
  int cycles = 0;
  double residual_drop_orders = 0.0;
  bool converged = false;
  flow::BreakdownCriteria breakdown_port;  // stored as flow::kPointBreakdownFields names them
  flow::BreakdownCriteria breakdown_starboard;

  bool operator==(const DatabasePointRow&) const = default;
};

DatabasePointRow point_row(int item, const flow::DatabasePoint& point);

// What a worker reports between checkpoints.
struct ProgressReport {
  std::vector<flow::StepRecord> rows;         // the steps since the last report, in order
  std::vector<DatabasePointRow> points;       // a database run's points since the last report
  std::optional<CheckpointRow> checkpoint;    // a checkpoint file now in place
  std::vector<int> checkpoint_steps_on_disk;  // with a checkpoint: the generations kept
  std::optional<double> eta_s;
};

// A row of a retried report that differs from the row stored for its step: the report is not
// the one applied before, and none of it is written.
class HistoryConflict : public std::runtime_error {
 public:
  HistoryConflict(std::size_t index, int step);
  std::size_t index() const { return index_; }  // in the report's rows

 private:
  std::size_t index_;
};

class ResultStore {
 public:
  explicit ResultStore(Db& db) : db_(db) {}

  // Discards the history beyond `step` and the registrations of checkpoints beyond it (a resumed
  // run recomputes them), and for a start afresh (step -1) its steady solution's. False if the
  // lease is gone.
  bool discard_after(const Lease& lease, int step);
  // Rows, checkpoint registration, progress and the lease's extension in one transaction.
  bool report(const Lease& lease, const ProgressReport& report, double lease_s);
  // The same for a report that may have been applied already: its sender (a remote worker) sends
  // it again when the answer was lost on the way. Rows stored exactly as given are kept as they
  // are, as is an identical checkpoint registration, so a replay only extends the lease and
  // adds no event; a row stored with other values throws HistoryConflict.
  bool report_retryable(const Lease& lease, const ProgressReport& report, double lease_s);
  // Registers the steady solution file `path` (with this SHA-256) of the lease's run, replacing
  // any earlier one. False if the lease is gone.
  bool store_steady_solution(const Lease& lease,
                             const std::string& path,
                             const std::string& sha256);
  // The run's end: outcomes (replacing any earlier), `succeeded`, the lease ended.
  bool complete(const Lease& lease, const std::vector<OutcomeRow>& outcomes);
  // A database run's end: the database in its HDF5 file `path` (with this SHA-256) registered
  // under a new id with its table and damping, `succeeded`, the lease ended. Returns the id,
  // nullopt if the lease is gone.
  std::optional<std::int64_t> complete_database(const Lease& lease,
                                                const flow::AeroDatabase& database,
                                                const std::string& path,
                                                const std::string& sha256);
  // Replaces the outcomes of a run (a re-classification of its stored history).
  void replace_outcomes(std::int64_t run_id, const std::vector<OutcomeRow>& outcomes);

  std::vector<flow::StepRecord> history(std::int64_t run_id);
  // Newest first.
  std::vector<CheckpointRow> checkpoints(std::int64_t run_id);
  std::vector<OutcomeRow> outcomes(std::int64_t run_id);
  std::optional<SteadySolutionRow> steady_solution(std::int64_t run_id);
  std::vector<DatabasePointRow> database_points(std::int64_t run_id);

 private:
  void insert_outcomes(std::int64_t run_id, const std::vector<OutcomeRow>& outcomes);
  // The run `succeeded`, its attempt ended, the event: inside the caller's transaction.
  void mark_succeeded(const Lease& lease, const nlohmann::json& event_data);
  // report() inside the caller's transaction, the lease already checked.
  void apply_report(const Lease& lease, const ProgressReport& report, double lease_s);

  Db& db_;
};

// The file name CheckpointStore (io/checkpoint.hpp) gives the checkpoint of `step`, for copies
// of a checkpoint made elsewhere: a server's upload, a remote worker's download.
std::string checkpoint_file_name(int step);

// A JSON document that is not what from_json reads: `path` names the member ("rows[3].tau").
class JsonFieldError : public std::invalid_argument {
 public:
  JsonFieldError(std::string path, std::string detail);
  const std::string& path() const { return path_; }
  const std::string& detail() const { return detail_; }

 private:
  std::string path_;
  std::string detail_;
};

nlohmann::json to_json(const CheckpointRow& c);
nlohmann::json to_json(const OutcomeRow& o);
nlohmann::json to_json(const flow::StepRecord& r);
nlohmann::json to_json(const DatabasePointRow& p);
// What a remote worker sends: the rows as to_json(StepRecord), checkpoint null when none.
nlohmann::json to_json(const ProgressReport& p);

// The inverses, for what travels over the REST API: from_json(to_json(x)) == x bit for bit
// (nlohmann writes doubles in the shortest form that reads back exactly). Strict: every member
// there with its type, null only where to_json writes null for "none", no member unknown (a
// misspelt or newer one would be dropped without a word); a report may leave out its points,
// and a point the breakdown criteria other than the primary one (an older worker's).
// Throws JsonFieldError with the path below `at`.
void from_json(const nlohmann::json& j, CheckpointRow& c, const std::string& at = "");
void from_json(const nlohmann::json& j, OutcomeRow& o, const std::string& at = "");
void from_json(const nlohmann::json& j, flow::StepRecord& r, const std::string& at = "");
void from_json(const nlohmann::json& j, DatabasePointRow& p, const std::string& at = "");
void from_json(const nlohmann::json& j, ProgressReport& p, const std::string& at = "");

}  // namespace rollsim::server
