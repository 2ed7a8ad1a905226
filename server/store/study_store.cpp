// SPDX-License-Identifier: MIT
#include "store/study_store.hpp"

#include <cmath>
#include <stdexcept>

#include "store/events.hpp"
#include "store/json_or_null.hpp"
#include "store/slurm_jobs.hpp"

namespace rollsim::server {
namespace {

const char* sql_operator(const std::string& op) {
  if (op == "eq") return "=";
  if (op == "ne") return "<>";
  if (op == "lt") return "<";
  if (op == "le") return "<=";
  if (op == "gt") return ">";
  if (op == "ge") return ">=";
  throw std::invalid_argument("unknown comparison '" + op + "' (eq, ne, lt, le, gt, ge)");
}

// The WHERE conditions of a run filter over `runs r`, with their values in order.
struct Conditions {
  std::string sql = "1";
  std::vector<nlohmann::json> values;

  void add(const std::string& condition, nlohmann::json value) {
    sql += " AND " + condition;
    values.push_back(std::move(value));
  }
};

Conditions conditions_of(const RunFilter& f) {
  Conditions c;
  if (f.study_id) c.add("r.study_id = ?", *f.study_id);
  if (f.state) c.add("r.state = ?", *f.state);
  if (f.outcome) c.add("r.outcome = ?", *f.outcome);
  if (f.branch) c.add("r.branch = ?", *f.branch);
  for (const ParameterFilter& p : f.parameters) {
    check(p);
    c.sql += " AND json_extract(r.case_json, ?) " + std::string(sql_operator(p.op)) + " ?";
    c.values.push_back("$." + p.path);
    c.values.push_back(p.value);
  }
  return c;
}

void bind_value(Statement& s, int i, const nlohmann::json& v) {
  if (v.is_number_integer()) {
    s.bind(i, v.get<std::int64_t>());
  } else if (v.is_number()) {
    s.bind(i, v.get<double>());
  } else if (v.is_string()) {
    s.bind(i, v.get<std::string>());
  } else if (v.is_boolean()) {
    s.bind(i, static_cast<std::int64_t>(v.get<bool>()));
  } else {
    s.bind(i, nullptr);
  }
}

constexpr const char* kRunColumns =
    "r.id, r.study_id, r.position, r.parameters_json, r.state, r.attempts, r.max_attempts, "
    "r.worker, r.step, r.steps_total, r.tau, r.tau_end, r.phi_deg, r.eta_s, r.outcome, r.branch, "
    "r.phi_eq_deg, r.error, r.created_at, r.started_at, r.finished_at, r.updated_at, "
    "r.fingerprint, r.engine";

nlohmann::json run_summary(const Statement& s) {
  const double tau = s.real(10), tau_end = s.real(11);
  const double step = static_cast<double>(s.int64(8)),
               steps_total = static_cast<double>(s.int64(9));
  return {{"id", s.int64(0)},
          {"study_id", s.int64(1)},
          {"position", s.int64(2)},
          {"parameters", nlohmann::json::parse(s.text(3))},
          {"state", s.text(4)},
          {"attempts", s.int64(5)},
          {"max_attempts", s.int64(6)},
          {"worker", json_or_null(s.opt_text(7))},
          {"step", s.int64(8)},
          {"steps_total", s.int64(9)},
          {"tau", tau},
          {"tau_end", tau_end},
          // Steps, not tau: a database run's steps are its items.
          {"progress", steps_total > 0.0 ? std::min(1.0, step / steps_total) : 1.0},
          {"phi_deg", json_or_null(s.opt_real(12))},
          {"eta_s", json_or_null(s.opt_real(13))},
          {"outcome", json_or_null(s.opt_text(14))},
          {"branch", json_or_null(s.opt_text(15))},
          {"phi_eq_deg", json_or_null(s.opt_real(16))},
          {"error", json_or_null(s.opt_text(17))},
          {"created_at", s.real(18)},
          {"started_at", json_or_null(s.opt_real(19))},
          {"finished_at", json_or_null(s.opt_real(20))},
          {"updated_at", s.real(21)},
          {"fingerprint", s.text(22)},
          {"engine", s.text(23)}};
}

int clamp_page_size(int n) { return std::max(1, std::min(n, 1000)); }

// Keyset pagination: `sql` selects id first and ends in "AND <id> > ? ORDER BY <id> LIMIT ?";
// one row more than the page says whether another page follows.
template <class RowToJson>
Page paged(Db& db,
           const std::string& sql,
           const Conditions& c,
           const PageRequest& page,
           RowToJson row_to_json) {
  const int size = clamp_page_size(page.page_size);
  Statement s(db, sql);
  int i = 1;
  for (const nlohmann::json& v : c.values) bind_value(s, i++, v);
  s.bind(i, page.after_id).bind(i + 1, size + 1);
  Page p;
  std::int64_t last = 0;
  int n = 0;
  while (s.step()) {
    if (n++ == size) {
      p.next_page_token = std::to_string(last);
      break;
    }
    p.items.push_back(row_to_json(s));
    last = s.int64(0);
  }
  return p;
}

}  // namespace

void check(const ParameterFilter& f) {
  sql_operator(f.op);
  bool ok = !f.path.empty() && f.path.front() != '.' && f.path.back() != '.' &&
            f.path.find("..") == std::string::npos;
  for (char ch : f.path) {
    ok = ok && (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '.');
  }
  if (!ok) throw std::invalid_argument("'" + f.path + "' is not a dotted case path");
  // Text compares above every number in SQLite: "lt=abc" would match every run.
  const bool ordered = f.op != "eq" && f.op != "ne";
  if ((ordered && !f.value.is_number()) ||
      (f.value.is_number_float() && !std::isfinite(f.value.get<double>()))) {
    throw std::invalid_argument(f.op + " needs a finite number, not " + f.value.dump());
  }
}

Submission StudyStore::submit(const Study& study,
                              const std::optional<std::string>& idempotency_key,
                              int max_attempts) {
  Transaction t(db_);
  if (idempotency_key) {
    Statement s(db_, "SELECT id FROM studies WHERE idempotency_key = ?");
    s.bind(1, *idempotency_key);
    if (s.step()) return {s.int64(0), false};
  }
  const double now = now_s();
  Statement s(db_,
              "INSERT INTO studies (name, description, engine, method, variables_json, "
              "document_json, spec_hash, idempotency_key, created_at) VALUES (?,?,?,?,?,?,?,?,?)");
  s.bind(1, study.name).bind(2, study.description).bind(3, study.engine).bind(4, study.method);
  s.bind(5, nlohmann::json(study.variables).dump()).bind(6, study.document.dump());
  s.bind(7, study.spec_hash).bind(8, idempotency_key).bind(9, now).run();
  const std::int64_t id = db_.last_insert_id();
  Statement r(db_,
              "INSERT INTO runs (study_id, position, parameters_json, case_json, fingerprint, "
              "engine, state, max_attempts, steps_total, tau_end, created_at, updated_at) "
              "VALUES (?,?,?,?,?,?,'queued',?,?,?,?,?)");
  for (const ExpandedRun& run : study.runs) {
    const double tau_end = run.case_json.at("time").at("tau_end").get<double>();
    r.bind(1, id).bind(2, run.index).bind(3, run.parameters.dump()).bind(4, run.case_json.dump());
    r.bind(5, run.fingerprint).bind(6, run.engine).bind(7, max_attempts);
    r.bind(8, run.steps_total).bind(9, tau_end);
    r.bind(10, now).bind(11, now).run();
    r.reset();
  }
  append_event(db_,
               "study.submitted",
               id,
               std::nullopt,
               {{"name", study.name}, {"runs", study.runs.size()}});
  t.commit();
  return {id, true};
}

nlohmann::json StudyStore::study_row(std::int64_t id) {
  Statement s(db_,
              "SELECT id, name, description, engine, method, variables_json, document_json, "
              "spec_hash, cancelled, created_at FROM studies WHERE id = ?");
  s.bind(1, id);
  if (!s.step()) return nullptr;
  nlohmann::json j = {{"id", s.int64(0)},
                      {"name", s.text(1)},
                      {"description", s.text(2)},
                      {"engine", s.text(3)},
                      {"method", s.text(4)},
                      {"variables", nlohmann::json::parse(s.text(5))},
                      {"document", nlohmann::json::parse(s.text(6))},
                      {"spec_hash", s.text(7)},
                      {"cancelled", s.int64(8) != 0},
                      {"created_at", s.real(9)}};
  nlohmann::json counts = {{"queued", 0},
                           {"running", 0},
                           {"succeeded", 0},
                           {"failed", 0},
                           {"cancelled", 0},
                           {"dead", 0}};
  Statement c(db_,
              "SELECT state, count(*), sum(min(1.0, CAST(step AS REAL) / max(steps_total, 1))) "
              "FROM runs "
              "WHERE study_id = ? GROUP BY state");
  c.bind(1, id);
  std::int64_t total = 0;
  double done = 0.0;
  while (c.step()) {
    counts[c.text(0)] = c.int64(1);
    total += c.int64(1);
    const std::string state = c.text(0);
    // Finished runs count whole whatever tau they stopped at.
    done += (state == "queued" || state == "running") ? c.real(2) : double(c.int64(1));
  }
  j["counts"] = counts;
  j["runs_total"] = total;
  j["progress"] = total > 0 ? done / double(total) : 0.0;
  return j;
}

std::optional<nlohmann::json> StudyStore::study(std::int64_t id) {
  nlohmann::json j = study_row(id);
  if (j.is_null()) return std::nullopt;
  return j;
}

Page StudyStore::studies(const PageRequest& page) {
  const int size = clamp_page_size(page.page_size);
  Statement s(db_, "SELECT id FROM studies WHERE id > ? ORDER BY id LIMIT ?");
  s.bind(1, page.after_id).bind(2, size + 1);
  std::vector<std::int64_t> ids;
  while (s.step()) ids.push_back(s.int64(0));
  Page p;
  for (std::size_t n = 0; n < ids.size() && n < std::size_t(size); ++n) {
    nlohmann::json j = study_row(ids[n]);
    j.erase("document");
    p.items.push_back(std::move(j));
  }
  if (ids.size() > std::size_t(size)) p.next_page_token = std::to_string(ids[size - 1]);
  return p;
}

std::optional<nlohmann::json> StudyStore::run(std::int64_t id) {
  Statement s(db_,
              std::string("SELECT ") + kRunColumns + ", r.case_json FROM runs r WHERE r.id = ?");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  nlohmann::json j = run_summary(s);
  j["case"] = nlohmann::json::parse(s.text(24));
  nlohmann::json attempts = nlohmann::json::array();
  Statement a(db_,
              "SELECT id, worker, started_at, ended_at, resumed_from_step, result, error "
              "FROM attempts WHERE run_id = ? ORDER BY id");
  a.bind(1, id);
  while (a.step()) {
    attempts.push_back({{"id", a.int64(0)},
                        {"worker", a.text(1)},
                        {"slurm_job_id", json_or_null(slurm_job_of_worker(a.text(1)))},
                        {"started_at", a.real(2)},
                        {"ended_at", json_or_null(a.opt_real(3))},
                        {"resumed_from_step", json_or_null(a.opt_int64(4))},
                        {"result", a.text(5)},
                        {"error", json_or_null(a.opt_text(6))}});
  }
  j["attempt_log"] = attempts;
  return j;
}

Page StudyStore::runs(const RunFilter& filter, const PageRequest& page) {
  const Conditions c = conditions_of(filter);
  return paged(db_,
               std::string("SELECT ") + kRunColumns + " FROM runs r WHERE " + c.sql +
                   " AND r.id > ? ORDER BY r.id LIMIT ?",
               c,
               page,
               run_summary);
}

Page StudyStore::outcomes(const OutcomeFilter& filter, const PageRequest& page) {
  Conditions c = conditions_of(filter.run);
  if (filter.kind) c.add("o.kind = ?", *filter.kind);
  if (filter.classification) c.add("o.classification = ?", *filter.classification);
  if (filter.branch) c.add("o.branch = ?", *filter.branch);
  const std::string sql =
      "SELECT o.id, o.run_id, r.study_id, r.parameters_json, o.kind, o.segment, o.tau_start, "
      "o.tau_end, o.delta_deg, o.classification, o.branch, o.phi_eq_deg, o.breakdown_port_x, "
      "o.breakdown_starboard_x, o.figures_json, o.rule FROM outcomes o JOIN runs r ON r.id = "
      "o.run_id WHERE " +
      c.sql + " AND o.id > ? ORDER BY o.id LIMIT ?";
  return paged(db_, sql, c, page, [](const Statement& s) -> nlohmann::json {
    return {{"id", s.int64(0)},
            {"run_id", s.int64(1)},
            {"study_id", s.int64(2)},
            {"parameters", nlohmann::json::parse(s.text(3))},
            {"kind", s.text(4)},
            {"segment", json_or_null(s.opt_int64(5))},
            {"tau_start", s.real(6)},
            {"tau_end", s.real(7)},
            {"delta_deg", s.real(8)},
            {"classification", s.text(9)},
            {"branch", s.text(10)},
            {"phi_eq_deg", json_or_null(s.opt_real(11))},
            {"breakdown_port_x", json_or_null(s.opt_real(12))},
            {"breakdown_starboard_x", json_or_null(s.opt_real(13))},
            {"figures", nlohmann::json::parse(s.text(14))},
            {"rule", s.text(15)}};
  });
}

std::optional<std::string> StudyStore::case_json(std::int64_t run_id) {
  Statement s(db_, "SELECT case_json FROM runs WHERE id = ?");
  s.bind(1, run_id);
  return s.step() ? std::optional(s.text(0)) : std::nullopt;
}

}  // namespace rollsim::server
