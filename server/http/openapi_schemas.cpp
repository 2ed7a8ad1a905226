// SPDX-License-Identifier: MIT
#include "http/openapi_schemas.hpp"

#include <string_view>
#include <utility>

namespace rollsim::server::oas {
namespace {

// {file name, text} of each schema/*.schema.json, written by embed_schemas.cmake.
constexpr std::pair<std::string_view, std::string_view> kSchemaFiles[] = {
#include "schemas.inc"
};

// The component of a schema file: case.schema.json is Case, study.schema.json StudyDocument
// (Study is the stored study that the routes answer).
std::string component_of(std::string_view file) {
  if (file == "study.schema.json") return "StudyDocument";
  std::string name(file.substr(0, file.find('.')));
  name[0] = static_cast<char>(name[0] - 'a' + 'A');
  return name;
}

// A schema file's references as the document's: its $defs are components of their own
// (<Component>_<def>, which generators resolve more readily than a pointer into another
// component), any other pointer stays inside the file's component, and another file is its
// component.
std::string component_ref(const std::string& ref, const std::string& self) {
  const std::size_t hash = ref.find('#');
  const std::string file = ref.substr(0, hash);
  const std::string pointer = hash == std::string::npos ? "" : ref.substr(hash + 1);
  const std::string component = file.empty() ? self : component_of(file);
  constexpr std::string_view kDefs = "/$defs/";
  if (pointer.rfind(kDefs, 0) == 0 && pointer.find('/', kDefs.size()) == std::string::npos) {
    return "#/components/schemas/" + component + "_" + pointer.substr(kDefs.size());
  }
  return "#/components/schemas/" + component + pointer;
}

void rewrite_refs(json& schema, const std::string& self) {
  if (schema.is_array()) {
    for (json& item : schema) rewrite_refs(item, self);
  } else if (schema.is_object()) {
    for (auto& [key, value] : schema.items()) {
      if (key == "$ref" && value.is_string()) {
        value = component_ref(value.get<std::string>(), self);
      } else {
        rewrite_refs(value, self);
      }
    }
  }
}

// The schema files as components, the same text that the server embeds.
void add_schema_files(json& schemas) {
  for (const auto& [file, text] : kSchemaFiles) {
    const std::string self = component_of(file);
    json schema = json::parse(text);
    // The document is the schemas' one resource (OpenAPI 3.1 gives it the dialect).
    schema.erase("$schema");
    rewrite_refs(schema, self);
    if (schema.contains("$defs")) {
      for (auto& [name, def] : schema["$defs"].items()) schemas[self + "_" + name] = def;
      schema.erase("$defs");
    }
    schemas[self] = std::move(schema);
  }
}

const json kTimestamp = {{"type", "number"}, {"description", "Unix time [s]"}};

json run_summary_properties() {
  return {{"id", integer(1)},
          {"study_id", integer(1)},
          {"position", integer(0)},
          {"parameters",
           {{"type", "object"}, {"description", "The study's variables: case path -> value"}}},
          {"state", ref("RunState")},
          {"attempts", integer(0)},
          {"max_attempts", integer(1)},
          {"worker", nullable(text(0, 1000))},
          {"step", integer(0)},
          {"steps_total", integer(0)},
          {"tau", number()},
          {"tau_end", number()},
          {"progress", {{"type", "number"}, {"minimum", 0}, {"maximum", 1}}},
          {"phi_deg", nullable(number())},
          {"eta_s", nullable(number())},
          {"outcome", nullable(text(0, 100))},
          {"branch", nullable(text(0, 100))},
          {"phi_eq_deg", nullable(number())},
          {"error", nullable(text(0, 100000))},
          {"created_at", kTimestamp},
          {"started_at", nullable(kTimestamp)},
          {"finished_at", nullable(kTimestamp)},
          {"updated_at", kTimestamp},
          {"fingerprint", text(1, 200)},
          {"engine", text(1, 100)}};
}

json study_summary_properties() {
  json counts = json::object();
  for (const std::string& state : kRunStates) counts[state] = integer(0);
  return {
      {"id", integer(1)},
      {"name", text(1, 100000)},
      {"description", text(0, 100000)},
      {"engine", text(0, 100)},
      {"method", text(0, 100)},
      {"variables", array({{"type", "string"}, {"description", "A case path the method varies"}})},
      {"spec_hash", text(1, 200)},
      {"cancelled", {{"type", "boolean"}}},
      {"created_at", kTimestamp},
      {"counts", object(counts, {}, false)},
      {"runs_total", integer(0)},
      {"progress", {{"type", "number"}, {"minimum", 0}, {"maximum", 1}}}};
}

json outcome_row_properties() {
  return {{"kind", one_of(kOutcomeKinds)},
          {"segment", nullable(integer(0))},
          {"tau_start", number()},
          {"tau_end", number()},
          {"delta_deg", number()},
          {"classification", ref("Classification")},
          {"branch", ref("Branch")},
          {"phi_eq_deg", nullable(number())},
          {"breakdown_port_x", nullable(number())},
          {"breakdown_starboard_x", nullable(number())},
          {"figures", {{"type", "object"}}},
          {"rule", text(0, 100000)}};
}

json database_summary_properties() {
  return {{"id", integer(1)},
          {"run_id", integer(1)},
          {"study_id", integer(1)},
          {"alpha_deg", number()},
          {"mach", number()},
          {"clp", number()},
          {"phi_deg", array(number())},
          {"path", text(1, 100000)},
          {"sha256", text(64, 64)},
          {"created_at", kTimestamp}};
}

// The keys in `properties`, all of them required: what the server always writes.
std::vector<std::string> keys_of(const json& properties) {
  std::vector<std::string> keys;
  for (const auto& [key, value] : properties.items()) keys.push_back(key);
  return keys;
}

json with(json properties, const json& more) {
  properties.update(more);
  return properties;
}

}  // namespace

const std::vector<std::string> kRunStates = {
    "queued", "running", "succeeded", "failed", "cancelled", "dead"};
const std::vector<std::string> kOutcomeKinds = {"hold", "end"};
// dynamics::Classification's, and the end of a run whose flow diverged (outcome_rows.cpp).
const std::vector<std::string> kClassifications = {
    "settled", "converging", "diverging", "departed", "undetermined", "flow-diverged"};
const std::vector<std::string> kBranches = {
    "symmetric", "port-burst", "starboard-burst", "both-burst", "trimmed", "unknown"};

json ref(const std::string& name) { return {{"$ref", "#/components/schemas/" + name}}; }

json integer(std::int64_t minimum, std::optional<std::int64_t> maximum) {
  json j = {{"type", "integer"}, {"minimum", minimum}};
  if (maximum) j["maximum"] = *maximum;
  return j;
}

json number() { return {{"type", "number"}}; }

json text(std::size_t min_length, std::size_t max_length) {
  return {{"type", "string"}, {"minLength", min_length}, {"maxLength", max_length}};
}

json one_of(const std::vector<std::string>& values) {
  return {{"type", "string"}, {"enum", values}};
}

json array(const json& items) { return {{"type", "array"}, {"items", items}}; }

json nullable(json schema) {
  if (schema.contains("$ref")) return {{"oneOf", json::array({schema, {{"type", "null"}}})}};
  schema["type"] = json::array({schema["type"], "null"});
  return schema;
}

json object(const json& properties, const std::vector<std::string>& required, bool closed) {
  json j = {{"type", "object"}, {"properties", properties}};
  if (!required.empty()) j["required"] = required;
  if (closed) j["additionalProperties"] = false;
  return j;
}

json page(const json& item) {
  return object(
      {{"items", array(item)},
       {"next_page_token",
        nullable({{"type", "string"},
                  {"description", "The page_token of the next page; null on the last"}})}},
      {"items", "next_page_token"},
      false);
}

json json_response(const std::string& description, const json& schema) {
  return {{"description", description}, {"content", {{"application/json", {{"schema", schema}}}}}};
}

json empty_response(const std::string& description) { return {{"description", description}}; }

json problem(const std::string& description) {
  return {{"description", description},
          {"content", {{"application/problem+json", {{"schema", ref("ProblemDetails")}}}}}};
}

json json_body(const json& schema) {
  return {{"required", true}, {"content", {{"application/json", {{"schema", schema}}}}}};
}

json header(const std::string& name,
            const json& schema,
            const std::string& description,
            bool required) {
  return {{"name", name},
          {"in", "header"},
          {"required", required},
          {"description", description},
          {"schema", schema}};
}

json components() {
  json schemas = json::object();
  add_schema_files(schemas);
  schemas["ProblemDetails"] =
      object({{"type", {{"type", "string"}, {"const", "about:blank"}}},
              {"title", text(1, 200)},
              {"status", integer(400, 599)},
              {"detail", {{"type", "string"}}},
              {"request_id",
               {{"type", "integer"},
                {"minimum", 1},
                {"description", "Of a 500: the number the server's log gives the failure"}}},
              {"errors",
               array(object({{"path",
                              {{"type", "string"},
                               {"description",
                                "The JSON path (\"\" the whole body), query parameter or header at "
                                "fault"}}},
                             {"detail", {{"type", "string"}}}},
                            {"path", "detail"},
                            true))}},
             {"type", "title", "status", "detail"},
             true);
  schemas["Health"] =
      object({{"status", {{"type", "string"}, {"const", "ok"}}}, {"schema_version", integer(1)}},
             {"status", "schema_version"},
             true);
  schemas["RunState"] = one_of(kRunStates);
  schemas["Classification"] = one_of(kClassifications);
  schemas["Branch"] = one_of(kBranches);
  const json study_summary = study_summary_properties();
  schemas["StudySummary"] = object(study_summary, keys_of(study_summary), true);
  const json study = with(study_summary, {{"document", ref("StudyDocument")}});
  schemas["Study"] = object(study, keys_of(study), true);
  const json run_summary = run_summary_properties();
  schemas["RunSummary"] = object(run_summary, keys_of(run_summary), true);
  const json attempt = {{"id", integer(1)},
                        {"worker", text(0, 1000)},
                        {"slurm_job_id", nullable(integer(1))},
                        {"started_at", kTimestamp},
                        {"ended_at", nullable(kTimestamp)},
                        {"resumed_from_step", nullable(integer(0))},
                        {"result", {{"type", "string"}}},
                        {"error", nullable({{"type", "string"}})}};
  const json run = with(run_summary,
                        {{"case", ref("Case")},
                         {"attempt_log", array(object(attempt, keys_of(attempt), true))},
                         {"steps_at_inner_max_cycles", integer(0)}});
  schemas["Run"] = object(run, keys_of(run), true);
  const json history_row = {{"step", integer(0)},
                            {"tau", number()},
                            {"phi_deg", number()},
                            {"dphi_dtau", number()},
                            {"Cl", number()},
                            {"delta_deg", number()},
                            {"CL", number()},
                            {"CD", number()},
                            {"Cn", number()},
                            {"inner_cycles", integer(0)},
                            {"inner_residual", number()},
                            {"inner_drop_orders", number()},
                            {"breakdown_port_x", nullable(number())},
                            {"breakdown_starboard_x", nullable(number())}};
  schemas["HistoryRow"] = object(history_row, keys_of(history_row), true);
  const json checkpoint = {{"step", integer(0)},
                           {"tau", number()},
                           {"path", text(1, 100000)},
                           {"sha256", text(64, 64)},
                           {"bytes", integer(0)},
                           {"created_at", kTimestamp}};
  schemas["Checkpoint"] = object(checkpoint, keys_of(checkpoint), true);
  const json outcome_row = outcome_row_properties();
  schemas["OutcomeRow"] = object(outcome_row, keys_of(outcome_row), true);
  const json outcome = with(outcome_row,
                            {{"id", integer(1)},
                             {"run_id", integer(1)},
                             {"study_id", integer(1)},
                             {"parameters", {{"type", "object"}}}});
  schemas["Outcome"] = object(outcome, keys_of(outcome), true);
  const json event = {{"id", integer(1)},
                      {"created_at", kTimestamp},
                      {"study_id", nullable(integer(1))},
                      {"run_id", nullable(integer(1))},
                      {"type", {{"type", "string"}, {"examples", {"run.progress"}}}},
                      {"data", {{"type", "object"}}}};
  schemas["Event"] = object(event, keys_of(event), true);
  // Breakdown positions vary with the builder's fields: points stay open.
  schemas["DatabasePoint"] = object({{"item", integer(0)},
                                     {"sweep", one_of({"up", "down"})},
                                     {"delta_deg", number()},
                                     {"phi_deg", number()},
                                     {"CL", number()},
                                     {"CD", number()},
                                     {"CY", number()},
                                     {"Cl", number()},
                                     {"Cm", number()},
                                     {"Cn", number()},
                                     {"cycles", integer(0)},
                                     {"residual_drop_orders", number()},
                                     {"converged", {{"type", "boolean"}}}},
                                    {"item", "sweep", "delta_deg", "phi_deg", "converged"},
                                    false);
  const json database_summary = database_summary_properties();
  schemas["DatabaseSummary"] = object(database_summary, keys_of(database_summary), true);
  const json database = with(database_summary,
                             {{"table", ref("Case_aero_table")},
                              {"damping", {{"type", "object"}}},
                              {"hysteresis_tolerance", number()},
                              {"hysteresis", array({{"type", "object"}})},
                              {"points", array(ref("DatabasePoint"))}});
  schemas["Database"] = object(database, keys_of(database), true);
  return schemas;
}

}  // namespace rollsim::server::oas
