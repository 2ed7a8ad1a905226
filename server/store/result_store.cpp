// SPDX-License-Identifier: MIT
#include "store/result_store.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <limits>
#include <string_view>

#include "case/case_json.hpp"
#include "store/events.hpp"
#include "store/json_or_null.hpp"

namespace rollsim::server {
namespace {

using json = nlohmann::json;

// The columns of a history row as read_step_record reads them.
constexpr std::string_view kHistoryColumns =
    "step, tau, phi_deg, dphi_dtau, Cl_roll, delta_deg, CL_lift, CD, Cn, inner_cycles, "
    "inner_residual, inner_drop_orders, breakdown_port_x, breakdown_starboard_x";

flow::StepRecord read_step_record(const Statement& s) {
  flow::StepRecord r;
  r.step = static_cast<int>(s.int64(0));
  r.tau = s.real(1);
  r.phi_deg = s.real(2);
  r.dphi_dtau = s.real(3);
  r.Cl = s.real(4);
  r.delta_deg = s.real(5);
  r.CL = s.real(6);
  r.CD = s.real(7);
  r.Cn = s.real(8);
  r.inner_cycles = static_cast<int>(s.int64(9));
  r.inner_residual = s.real(10);
  r.inner_drop_orders = s.real(11);
  r.breakdown_port_x = s.opt_real(12);
  r.breakdown_starboard_x = s.opt_real(13);
  return r;
}

// The columns of a point after run_id, as apply_report binds them and database_points reads
// them: the breakdown fields last.
std::string point_columns() {
  std::string columns =
      "item, sweep, delta_deg, phi_deg, CL_lift, CD, CY, Cl_roll, Cm, Cn, cycles, "
      "residual_drop_orders, converged";
  for (const flow::PointBreakdownField& b : flow::kPointBreakdownFields) {
    columns += std::string(", ") + b.name;
  }
  return columns;
}
constexpr int kPointColumnsBeforeBreakdown = 13;

// The members of the JSON object `j` at path `at`, read as from_json promises: each one there
// with its type, and none that `known` does not list.
class Members {
 public:
  Members(const json& j, std::string at, const std::vector<std::string_view>& known)
      : j_(j), at_(std::move(at)) {
    if (!j_.is_object()) throw JsonFieldError(at_, "must be an object");
    for (const auto& [key, value] : j_.items()) {
      if (std::find(known.begin(), known.end(), key) == known.end()) {
        throw JsonFieldError(path(key), "is not a member of this object");
      }
    }
  }

  std::string path(std::string_view key) const {
    return at_.empty() ? std::string(key) : at_ + "." + std::string(key);
  }

  const json& any(std::string_view key) const {
    const auto it = j_.find(key);
    if (it == j_.end()) throw JsonFieldError(path(key), "is missing");
    return *it;
  }
  bool is_null(std::string_view key) const { return any(key).is_null(); }

  double number(std::string_view key) const {
    const json& v = any(key);
    if (!v.is_number()) throw JsonFieldError(path(key), "must be a number");
    return v.get<double>();
  }
  std::int64_t int64(std::string_view key) const {
    const json& v = any(key);
    if (!v.is_number_integer()) throw JsonFieldError(path(key), "must be an integer");
    if (v.is_number_unsigned() &&
        v.get<std::uint64_t>() >
            static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
      throw JsonFieldError(path(key), "is out of range");
    }
    return v.get<std::int64_t>();
  }
  int integer(std::string_view key) const {
    const std::int64_t v = int64(key);
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
      throw JsonFieldError(path(key), "is out of range");
    }
    return static_cast<int>(v);
  }
  std::string text(std::string_view key) const {
    const json& v = any(key);
    if (!v.is_string()) throw JsonFieldError(path(key), "must be a string");
    return v.get<std::string>();
  }
  const json& array(std::string_view key) const {
    const json& v = any(key);
    if (!v.is_array()) throw JsonFieldError(path(key), "must be an array");
    return v;
  }
  std::optional<double> optional_number(std::string_view key) const {
    return is_null(key) ? std::nullopt : std::optional(number(key));
  }
  // A member that senders older than it leave out: none then, as when null.
  std::optional<double> newer_optional_number(std::string_view key) const {
    return j_.contains(key) ? optional_number(key) : std::nullopt;
  }
  std::optional<int> optional_integer(std::string_view key) const {
    return is_null(key) ? std::nullopt : std::optional(integer(key));
  }

 private:
  const json& j_;
  std::string at_;
};

json damping_json(const flow::RollDamping& d) {
  json fit = nullptr;
  if (d.free_decay_fit) {
    const dynamics::DampedFit& f = *d.free_decay_fit;
    fit = {{"phi_eq_deg", f.phi_eq_deg},
           {"amplitude_deg", f.amplitude_deg},
           {"frequency", f.frequency},
           {"damping", f.damping},
           {"r_squared", f.r_squared},
           {"damping_stderr", f.damping_stderr}};
  }
  return {{"clp", d.clp},
          {"cl0", d.cl0},
          {"cl_phi", d.cl_phi},
          {"r_squared", d.r_squared},
          {"samples", d.samples},
          {"predicted_frequency", json_or_null(d.predicted_frequency)},
          {"clp_free_decay", json_or_null(d.clp_free_decay)},
          {"free_decay_fit", fit}};
}

std::string element_path(const std::string& at, std::size_t i) {
  return at + "[" + std::to_string(i) + "]";
}

}  // namespace

HistoryConflict::HistoryConflict(std::size_t index, int step)
    : std::runtime_error("rows[" + std::to_string(index) + "]: step " + std::to_string(step) +
                         " is stored with other values; this report is not a retry of the one "
                         "applied"),
      index_(index) {}

JsonFieldError::JsonFieldError(std::string path, std::string detail)
    : std::invalid_argument((path.empty() ? "the document" : path) + ": " + detail),
      path_(std::move(path)),
      detail_(std::move(detail)) {}

std::string checkpoint_file_name(int step) {
  char name[32];
  std::snprintf(name, sizeof name, "step-%08d.h5", step);
  return name;
}

bool ResultStore::discard_after(const Lease& lease, int step) {
  Transaction t(db_);
  if (!lease_holds(db_, lease)) return false;
  Statement h(db_, "DELETE FROM history WHERE run_id = ? AND step > ?");
  h.bind(1, lease.run_id).bind(2, step).run();
  Statement c(db_, "DELETE FROM checkpoints WHERE run_id = ? AND step > ?");
  c.bind(1, lease.run_id).bind(2, step).run();
  Statement p(db_, "DELETE FROM database_points WHERE run_id = ? AND item > ?");
  p.bind(1, lease.run_id).bind(2, step).run();
  if (step < 0) {
    Statement s(db_, "DELETE FROM steady_solutions WHERE run_id = ?");
    s.bind(1, lease.run_id).run();
  }
  Statement r(db_,
              "UPDATE runs SET step = coalesce((SELECT max(step) FROM history WHERE run_id = ?1), "
              "0), tau = coalesce((SELECT tau FROM history WHERE run_id = ?1 ORDER BY step DESC "
              "LIMIT 1), 0) WHERE id = ?1");
  r.bind(1, lease.run_id).run();
  Statement a(db_, "UPDATE attempts SET resumed_from_step = ? WHERE lease_token = ?");
  if (step >= 0)
    a.bind(1, step);
  else
    a.bind(1, nullptr);
  a.bind(2, lease.token).run();
  t.commit();
  return true;
}

bool ResultStore::report(const Lease& lease, const ProgressReport& report, double lease_s) {
  Transaction t(db_);
  if (!lease_holds(db_, lease)) return false;
  apply_report(lease, report, lease_s);
  t.commit();
  return true;
}

bool ResultStore::report_retryable(const Lease& lease,
                                   const ProgressReport& report,
                                   double lease_s) {
  Transaction t(db_);
  if (!lease_holds(db_, lease)) return false;
  ProgressReport fresh;
  fresh.eta_s = report.eta_s;
  Statement stored(
      db_,
      "SELECT " + std::string(kHistoryColumns) + " FROM history WHERE run_id = ? AND step = ?");
  for (std::size_t i = 0; i < report.rows.size(); ++i) {
    const flow::StepRecord& r = report.rows[i];
    stored.bind(1, lease.run_id).bind(2, r.step);
    if (!stored.step()) {
      fresh.rows.push_back(r);
    } else if (read_step_record(stored) != r) {
      throw HistoryConflict(i, r.step);
    }
    stored.reset();
  }
  // A point is computed once per lease, so a stored item is this report's own, applied before.
  Statement stored_point(db_, "SELECT 1 FROM database_points WHERE run_id = ? AND item = ?");
  for (const DatabasePointRow& p : report.points) {
    stored_point.bind(1, lease.run_id).bind(2, p.item);
    if (!stored_point.step()) fresh.points.push_back(p);
    stored_point.reset();
  }
  if (report.checkpoint) {
    const CheckpointRow& c = *report.checkpoint;
    Statement registered(db_,
                         "SELECT 1 FROM checkpoints WHERE run_id = ? AND step = ? AND tau = ? "
                         "AND path = ? AND sha256 = ? AND bytes = ?");
    registered.bind(1, lease.run_id).bind(2, c.step).bind(3, c.tau).bind(4, c.path);
    registered.bind(5, c.sha256).bind(6, c.bytes);
    if (!registered.step()) {
      fresh.checkpoint = c;
      fresh.checkpoint_steps_on_disk = report.checkpoint_steps_on_disk;
    }
  }
  apply_report(lease, fresh, lease_s);
  t.commit();
  return true;
}

void ResultStore::apply_report(const Lease& lease, const ProgressReport& report, double lease_s) {
  Statement row(
      db_,
      "INSERT INTO history (run_id, step, tau, phi_deg, dphi_dtau, Cl_roll, delta_deg, "
      "CL_lift, CD, Cn, inner_cycles, inner_residual, inner_drop_orders, breakdown_port_x, "
      "breakdown_starboard_x) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  for (const flow::StepRecord& r : report.rows) {
    row.bind(1, lease.run_id).bind(2, r.step).bind(3, r.tau).bind(4, r.phi_deg);
    row.bind(5, r.dphi_dtau).bind(6, r.Cl).bind(7, r.delta_deg).bind(8, r.CL).bind(9, r.CD);
    row.bind(10, r.Cn).bind(11, r.inner_cycles).bind(12, r.inner_residual);
    row.bind(13, r.inner_drop_orders).bind(14, r.breakdown_port_x);
    row.bind(15, r.breakdown_starboard_x);
    row.run();
    row.reset();
  }
  std::string placeholders = "?";
  for (int n = 0; n < kPointColumnsBeforeBreakdown + std::ssize(flow::kPointBreakdownFields); ++n) {
    placeholders += ",?";
  }
  Statement point(db_,
                  "INSERT INTO database_points (run_id, " + point_columns() + ") VALUES (" +
                      placeholders + ")");
  for (const DatabasePointRow& p : report.points) {
    point.bind(1, lease.run_id).bind(2, p.item).bind(3, p.sweep).bind(4, p.delta_deg);
    point.bind(5, p.phi_deg).bind(6, p.CL).bind(7, p.CD).bind(8, p.CY).bind(9, p.Cl);
    point.bind(10, p.Cm).bind(11, p.Cn).bind(12, p.cycles).bind(13, p.residual_drop_orders);
    point.bind(14, p.converged ? 1 : 0);
    int column = kPointColumnsBeforeBreakdown + 2;
    for (const flow::PointBreakdownField& b : flow::kPointBreakdownFields) {
      point.bind(column++, flow::breakdown_field(p, b));
    }
    point.run();
    point.reset();
  }
  const double now = now_s();
  const std::optional<std::int64_t> study_id = study_of_run(db_, lease.run_id);
  if (report.checkpoint) {
    const CheckpointRow& c = *report.checkpoint;
    Statement s(db_,
                "INSERT OR REPLACE INTO checkpoints (run_id, step, tau, path, sha256, bytes, "
                "created_at) VALUES (?,?,?,?,?,?,?)");
    s.bind(1, lease.run_id).bind(2, c.step).bind(3, c.tau).bind(4, c.path).bind(5, c.sha256);
    s.bind(6, c.bytes).bind(7, now).run();
    // The store on disk keeps two generations; registrations of deleted files go with them.
    Statement existing(db_, "SELECT step FROM checkpoints WHERE run_id = ?");
    existing.bind(1, lease.run_id);
    std::vector<int> gone;
    while (existing.step()) {
      const int step = static_cast<int>(existing.int64(0));
      const auto& kept = report.checkpoint_steps_on_disk;
      if (std::find(kept.begin(), kept.end(), step) == kept.end()) gone.push_back(step);
    }
    Statement drop(db_, "DELETE FROM checkpoints WHERE run_id = ? AND step = ?");
    for (int step : gone) {
      drop.bind(1, lease.run_id).bind(2, step).run();
      drop.reset();
    }
    append_event(db_, "run.checkpoint", study_id, lease.run_id, {{"step", c.step}, {"tau", c.tau}});
  }
  if (!report.rows.empty()) {
    const flow::StepRecord& last = report.rows.back();
    Statement u(db_,
                "UPDATE runs SET step = ?, tau = ?, phi_deg = ?, eta_s = ?, lease_expires = ?, "
                "updated_at = ? WHERE id = ?");
    u.bind(1, last.step).bind(2, last.tau).bind(3, last.phi_deg).bind(4, report.eta_s);
    u.bind(5, now + lease_s).bind(6, now).bind(7, lease.run_id).run();
    append_event(db_,
                 "run.progress",
                 study_id,
                 lease.run_id,
                 {{"step", last.step},
                  {"tau", last.tau},
                  {"phi_deg", last.phi_deg},
                  {"Cl", last.Cl},
                  {"delta_deg", last.delta_deg},
                  {"eta_s", json_or_null(report.eta_s)},
                  {"rows", report.rows.size()}});
  } else if (!report.points.empty()) {
    // A database run's progress: its steps are the items done.
    const DatabasePointRow& last = report.points.back();
    Statement u(db_,
                "UPDATE runs SET step = ?, phi_deg = ?, eta_s = ?, lease_expires = ?, "
                "updated_at = ? WHERE id = ?");
    u.bind(1, last.item).bind(2, last.phi_deg).bind(3, report.eta_s).bind(4, now + lease_s);
    u.bind(5, now).bind(6, lease.run_id).run();
    append_event(db_,
                 "run.progress",
                 study_id,
                 lease.run_id,
                 {{"step", last.item},
                  {"sweep", last.sweep},
                  {"phi_deg", last.phi_deg},
                  {"delta_deg", last.delta_deg},
                  {"Cl", last.Cl},
                  {"eta_s", json_or_null(report.eta_s)},
                  {"points", report.points.size()}});
  } else {
    Statement u(db_, "UPDATE runs SET lease_expires = ? WHERE id = ?");
    u.bind(1, now + lease_s).bind(2, lease.run_id).run();
  }
}

void ResultStore::insert_outcomes(std::int64_t run_id, const std::vector<OutcomeRow>& outcomes) {
  Statement d(db_, "DELETE FROM outcomes WHERE run_id = ?");
  d.bind(1, run_id).run();
  Statement s(db_,
              "INSERT INTO outcomes (run_id, kind, segment, tau_start, tau_end, delta_deg, "
              "classification, branch, phi_eq_deg, breakdown_port_x, breakdown_starboard_x, "
              "figures_json, rule, created_at) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  const double now = now_s();
  const OutcomeRow* end = nullptr;
  for (const OutcomeRow& o : outcomes) {
    s.bind(1, run_id).bind(2, o.kind).bind(3, o.segment).bind(4, o.tau_start).bind(5, o.tau_end);
    s.bind(6, o.delta_deg).bind(7, o.classification).bind(8, o.branch).bind(9, o.phi_eq_deg);
    s.bind(10, o.breakdown_port_x).bind(11, o.breakdown_starboard_x).bind(12, o.figures.dump());
    s.bind(13, o.rule).bind(14, now).run();
    s.reset();
    if (o.kind == "end") end = &o;
  }
  Statement u(db_, "UPDATE runs SET outcome = ?, branch = ?, phi_eq_deg = ? WHERE id = ?");
  if (end) {
    u.bind(1, end->classification).bind(2, end->branch).bind(3, end->phi_eq_deg);
  } else {
    u.bind(1, nullptr).bind(2, nullptr).bind(3, nullptr);
  }
  u.bind(4, run_id).run();
}

bool ResultStore::complete(const Lease& lease, const std::vector<OutcomeRow>& outcomes) {
  Transaction t(db_);
  if (!lease_holds(db_, lease)) return false;
  insert_outcomes(lease.run_id, outcomes);
  nlohmann::json summary = nlohmann::json::array();
  for (const OutcomeRow& o : outcomes) summary.push_back(to_json(o));
  mark_succeeded(lease, {{"outcomes", summary}});
  t.commit();
  return true;
}

void ResultStore::mark_succeeded(const Lease& lease, const nlohmann::json& event_data) {
  const double now = now_s();
  Statement s(db_,
              "UPDATE runs SET state = 'succeeded', lease_token = NULL, lease_expires = NULL, "
              "eta_s = 0, finished_at = ?1, updated_at = ?1 WHERE id = ?2");
  s.bind(1, now).bind(2, lease.run_id).run();
  Statement a(db_, "UPDATE attempts SET ended_at = ?, result = 'succeeded' WHERE lease_token = ?");
  a.bind(1, now).bind(2, lease.token).run();
  append_event(db_, "run.succeeded", study_of_run(db_, lease.run_id), lease.run_id, event_data);
}

std::optional<std::int64_t> ResultStore::complete_database(const Lease& lease,
                                                           const flow::AeroDatabase& database,
                                                           const std::string& path,
                                                           const std::string& sha256) {
  const nlohmann::json table = rollsim::to_json(flow::table_of(database));
  const nlohmann::json damping = damping_json(*database.damping);
  Transaction t(db_);
  if (!lease_holds(db_, lease)) return std::nullopt;
  const double now = now_s();
  Statement d(db_,
              "INSERT INTO databases (run_id, alpha_deg, mach, table_json, damping_json, path, "
              "sha256, created_at) VALUES (?,?,?,?,?,?,?,?) ON CONFLICT (run_id) DO UPDATE SET "
              "alpha_deg = excluded.alpha_deg, mach = excluded.mach, table_json = "
              "excluded.table_json, damping_json = excluded.damping_json, path = excluded.path, "
              "sha256 = excluded.sha256, created_at = excluded.created_at RETURNING id");
  d.bind(1, lease.run_id).bind(2, database.alpha_deg).bind(3, database.mach);
  d.bind(4, table.dump()).bind(5, damping.dump()).bind(6, path).bind(7, sha256).bind(8, now);
  d.step();
  const std::int64_t id = d.int64(0);
  d.reset();
  // The last item, the damping, has no point to report the progress with.
  Statement s(db_, "UPDATE runs SET outcome = 'database', step = steps_total WHERE id = ?");
  s.bind(1, lease.run_id).run();
  mark_succeeded(lease, {{"database", id}, {"clp", database.damping->clp}});
  t.commit();
  return id;
}

std::vector<DatabasePointRow> ResultStore::database_points(std::int64_t run_id) {
  Statement s(db_,
              "SELECT " + point_columns() + " FROM database_points WHERE run_id = ? ORDER BY item");
  s.bind(1, run_id);
  std::vector<DatabasePointRow> out;
  while (s.step()) {
    out.push_back({static_cast<int>(s.int64(0)),
                   s.text(1),
                   s.real(2),
                   s.real(3),
                   s.real(4),
                   s.real(5),
                   s.real(6),
                   s.real(7),
                   s.real(8),
                   s.real(9),
                   static_cast<int>(s.int64(10)),
                   s.real(11),
                   s.int64(12) == 1,
                   {},
                   {}});
    DatabasePointRow& p = out.back();
    int column = kPointColumnsBeforeBreakdown;
    for (const flow::PointBreakdownField& b : flow::kPointBreakdownFields) {
      flow::breakdown_field(p, b) = s.opt_real(column++);
    }
  }
  return out;
}

void ResultStore::replace_outcomes(std::int64_t run_id, const std::vector<OutcomeRow>& outcomes) {
  Transaction t(db_);
  insert_outcomes(run_id, outcomes);
  append_event(db_, "run.classified", study_of_run(db_, run_id), run_id, {});
  t.commit();
}

std::vector<flow::StepRecord> ResultStore::history(std::int64_t run_id) {
  Statement s(
      db_,
      "SELECT " + std::string(kHistoryColumns) + " FROM history WHERE run_id = ? ORDER BY step");
  s.bind(1, run_id);
  std::vector<flow::StepRecord> out;
  while (s.step()) out.push_back(read_step_record(s));
  return out;
}

bool ResultStore::store_steady_solution(const Lease& lease,
                                        const std::string& path,
                                        const std::string& sha256) {
  const auto bytes = static_cast<std::int64_t>(std::filesystem::file_size(path));
  Transaction t(db_);
  if (!lease_holds(db_, lease)) return false;
  Statement s(db_,
              "INSERT INTO steady_solutions (run_id, path, sha256, bytes, created_at) "
              "VALUES (?,?,?,?,?) ON CONFLICT (run_id) DO UPDATE SET path = excluded.path, "
              "sha256 = excluded.sha256, bytes = excluded.bytes, created_at = excluded.created_at");
  s.bind(1, lease.run_id).bind(2, path).bind(3, sha256).bind(4, bytes).bind(5, now_s()).run();
  t.commit();
  return true;
}

std::optional<SteadySolutionRow> ResultStore::steady_solution(std::int64_t run_id) {
  Statement s(db_, "SELECT path, sha256, bytes, created_at FROM steady_solutions WHERE run_id = ?");
  s.bind(1, run_id);
  if (!s.step()) return std::nullopt;
  return SteadySolutionRow{s.text(0), s.text(1), s.int64(2), s.real(3)};
}

std::vector<CheckpointRow> ResultStore::checkpoints(std::int64_t run_id) {
  Statement s(db_,
              "SELECT step, tau, path, sha256, bytes, created_at FROM checkpoints "
              "WHERE run_id = ? ORDER BY step DESC");
  s.bind(1, run_id);
  std::vector<CheckpointRow> out;
  while (s.step()) {
    out.push_back(
        {static_cast<int>(s.int64(0)), s.real(1), s.text(2), s.text(3), s.int64(4), s.real(5)});
  }
  return out;
}

std::vector<OutcomeRow> ResultStore::outcomes(std::int64_t run_id) {
  Statement s(db_,
              "SELECT kind, segment, tau_start, tau_end, delta_deg, classification, branch, "
              "phi_eq_deg, breakdown_port_x, breakdown_starboard_x, figures_json, rule "
              "FROM outcomes WHERE run_id = ? ORDER BY id");
  s.bind(1, run_id);
  std::vector<OutcomeRow> out;
  while (s.step()) {
    OutcomeRow o;
    o.kind = s.text(0);
    if (const auto seg = s.opt_int64(1)) o.segment = static_cast<int>(*seg);
    o.tau_start = s.real(2);
    o.tau_end = s.real(3);
    o.delta_deg = s.real(4);
    o.classification = s.text(5);
    o.branch = s.text(6);
    o.phi_eq_deg = s.opt_real(7);
    o.breakdown_port_x = s.opt_real(8);
    o.breakdown_starboard_x = s.opt_real(9);
    o.figures = nlohmann::json::parse(s.text(10));
    o.rule = s.text(11);
    out.push_back(std::move(o));
  }
  return out;
}

nlohmann::json to_json(const CheckpointRow& c) {
  return {{"step", c.step},
          {"tau", c.tau},
          {"path", c.path},
          {"sha256", c.sha256},
          {"bytes", c.bytes},
          {"created_at", c.created_at}};
}

nlohmann::json to_json(const OutcomeRow& o) {
  return {{"kind", o.kind},
          {"segment", json_or_null(o.segment)},
          {"tau_start", o.tau_start},
          {"tau_end", o.tau_end},
          {"delta_deg", o.delta_deg},
          {"classification", o.classification},
          {"branch", o.branch},
          {"phi_eq_deg", json_or_null(o.phi_eq_deg)},
          {"breakdown_port_x", json_or_null(o.breakdown_port_x)},
          {"breakdown_starboard_x", json_or_null(o.breakdown_starboard_x)},
          {"figures", o.figures},
          {"rule", o.rule}};
}

nlohmann::json to_json(const flow::StepRecord& r) {
  return {{"step", r.step},
          {"tau", r.tau},
          {"phi_deg", r.phi_deg},
          {"dphi_dtau", r.dphi_dtau},
          {"Cl", r.Cl},
          {"delta_deg", r.delta_deg},
          {"CL", r.CL},
          {"CD", r.CD},
          {"Cn", r.Cn},
          {"inner_cycles", r.inner_cycles},
          {"inner_residual", r.inner_residual},
          {"inner_drop_orders", r.inner_drop_orders},
          {"breakdown_port_x", json_or_null(r.breakdown_port_x)},
          {"breakdown_starboard_x", json_or_null(r.breakdown_starboard_x)}};
}

DatabasePointRow point_row(int item, const flow::DatabasePoint& p) {
  return {item,
          p.up ? "up" : "down",
          p.delta_deg,
          p.phi_deg,
          p.forces.CL,
          p.forces.CD,
          p.forces.CY,
          p.forces.Cl(),
          p.forces.Cm(),
          p.forces.Cn(),
          p.cycles,
          p.residual_drop_orders,
          p.converged,
          p.breakdown_port,
          p.breakdown_starboard};
}

json to_json(const DatabasePointRow& p) {
  json j = {{"item", p.item},
            {"sweep", p.sweep},
            {"delta_deg", p.delta_deg},
            {"phi_deg", p.phi_deg},
            {"CL", p.CL},
            {"CD", p.CD},
            {"CY", p.CY},
            {"Cl", p.Cl},
            {"Cm", p.Cm},
            {"Cn", p.Cn},
            {"cycles", p.cycles},
            {"residual_drop_orders", p.residual_drop_orders},
            {"converged", p.converged}};
  for (const flow::PointBreakdownField& b : flow::kPointBreakdownFields) {
    j[b.name] = json_or_null(flow::breakdown_field(p, b));
  }
  return j;
}

json to_json(const ProgressReport& p) {
  json rows = json::array();
  for (const flow::StepRecord& r : p.rows) rows.push_back(to_json(r));
  json points = json::array();
  for (const DatabasePointRow& r : p.points) points.push_back(to_json(r));
  return {{"rows", rows},
          {"points", points},
          {"checkpoint", p.checkpoint ? to_json(*p.checkpoint) : json()},
          {"checkpoint_steps_on_disk", p.checkpoint_steps_on_disk},
          {"eta_s", json_or_null(p.eta_s)}};
}

void from_json(const json& j, CheckpointRow& c, const std::string& at) {
  const Members m(j, at, {"step", "tau", "path", "sha256", "bytes", "created_at"});
  c.step = m.integer("step");
  c.tau = m.number("tau");
  c.path = m.text("path");
  c.sha256 = m.text("sha256");
  c.bytes = m.int64("bytes");
  c.created_at = m.number("created_at");
}

void from_json(const json& j, OutcomeRow& o, const std::string& at) {
  const Members m(j,
                  at,
                  {"kind",
                   "segment",
                   "tau_start",
                   "tau_end",
                   "delta_deg",
                   "classification",
                   "branch",
                   "phi_eq_deg",
                   "breakdown_port_x",
                   "breakdown_starboard_x",
                   "figures",
                   "rule"});
  o.kind = m.text("kind");
  o.segment = m.optional_integer("segment");
  o.tau_start = m.number("tau_start");
  o.tau_end = m.number("tau_end");
  o.delta_deg = m.number("delta_deg");
  o.classification = m.text("classification");
  o.branch = m.text("branch");
  o.phi_eq_deg = m.optional_number("phi_eq_deg");
  o.breakdown_port_x = m.optional_number("breakdown_port_x");
  o.breakdown_starboard_x = m.optional_number("breakdown_starboard_x");
  o.figures = m.any("figures");
  if (!o.figures.is_object()) throw JsonFieldError(m.path("figures"), "must be an object");
  o.rule = m.text("rule");
}

void from_json(const json& j, flow::StepRecord& r, const std::string& at) {
  const Members m(j,
                  at,
                  {"step",
                   "tau",
                   "phi_deg",
                   "dphi_dtau",
                   "Cl",
                   "delta_deg",
                   "CL",
                   "CD",
                   "Cn",
                   "inner_cycles",
                   "inner_residual",
                   "inner_drop_orders",
                   "breakdown_port_x",
                   "breakdown_starboard_x"});
  r.step = m.integer("step");
  r.tau = m.number("tau");
  r.phi_deg = m.number("phi_deg");
  r.dphi_dtau = m.number("dphi_dtau");
  r.Cl = m.number("Cl");
  r.delta_deg = m.number("delta_deg");
  r.CL = m.number("CL");
  r.CD = m.number("CD");
  r.Cn = m.number("Cn");
  r.inner_cycles = m.integer("inner_cycles");
  r.inner_residual = m.number("inner_residual");
  r.inner_drop_orders = m.number("inner_drop_orders");
  r.breakdown_port_x = m.optional_number("breakdown_port_x");
  r.breakdown_starboard_x = m.optional_number("breakdown_starboard_x");
}

void from_json(const json& j, DatabasePointRow& p, const std::string& at) {
  std::vector<std::string_view> known = {"item",
                                         "sweep",
                                         "delta_deg",
                                         "phi_deg",
                                         "CL",
                                         "CD",
                                         "CY",
                                         "Cl",
                                         "Cm",
                                         "Cn",
                                         "cycles",
                                         "residual_drop_orders",
                                         "converged"};
  for (const flow::PointBreakdownField& b : flow::kPointBreakdownFields) known.push_back(b.name);
  const Members m(j, at, known);
  p.item = m.integer("item");
  p.sweep = m.text("sweep");
  if (p.sweep != "up" && p.sweep != "down")
    throw JsonFieldError(m.path("sweep"), "must be up or down");
  p.delta_deg = m.number("delta_deg");
  p.phi_deg = m.number("phi_deg");
  p.CL = m.number("CL");
  p.CD = m.number("CD");
  p.CY = m.number("CY");
  p.Cl = m.number("Cl");
  p.Cm = m.number("Cm");
  p.Cn = m.number("Cn");
  p.cycles = m.integer("cycles");
  p.residual_drop_orders = m.number("residual_drop_orders");
  const json& converged = m.any("converged");
  if (!converged.is_boolean()) throw JsonFieldError(m.path("converged"), "must be true or false");
  p.converged = converged.get<bool>();
  for (const flow::PointBreakdownField& b : flow::kPointBreakdownFields) {
    flow::breakdown_field(p, b) =
        flow::is_primary(b) ? m.optional_number(b.name) : m.newer_optional_number(b.name);
  }
}

void from_json(const json& j, ProgressReport& p, const std::string& at) {
  const Members m(j, at, {"rows", "points", "checkpoint", "checkpoint_steps_on_disk", "eta_s"});
  // Only a database run has points: the member may be left out.
  p.points.clear();
  if (j.contains("points")) {
    const json& points = m.array("points");
    p.points.assign(points.size(), {});
    for (std::size_t i = 0; i < points.size(); ++i) {
      from_json(points[i], p.points[i], element_path(m.path("points"), i));
    }
  }
  const json& rows = m.array("rows");
  p.rows.assign(rows.size(), {});
  for (std::size_t i = 0; i < rows.size(); ++i) {
    from_json(rows[i], p.rows[i], element_path(m.path("rows"), i));
    if (i > 0 && p.rows[i].step <= p.rows[i - 1].step) {
      throw JsonFieldError(element_path(m.path("rows"), i) + ".step",
                           "must be greater than the step of the row before");
    }
  }
  p.checkpoint.reset();
  if (!m.is_null("checkpoint"))
    from_json(m.any("checkpoint"), p.checkpoint.emplace(), m.path("checkpoint"));
  const json& steps = m.array("checkpoint_steps_on_disk");
  p.checkpoint_steps_on_disk.clear();
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const std::string path = element_path(m.path("checkpoint_steps_on_disk"), i);
    if (!steps[i].is_number_integer() || steps[i].get<std::int64_t>() < 0 ||
        steps[i].get<std::int64_t>() > std::numeric_limits<int>::max()) {
      throw JsonFieldError(path, "must be a step (an integer >= 0)");
    }
    p.checkpoint_steps_on_disk.push_back(steps[i].get<int>());
  }
  p.eta_s = m.optional_number("eta_s");
}

}  // namespace rollsim::server
