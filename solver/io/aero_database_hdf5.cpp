// SPDX-License-Identifier: MIT
#include "io/aero_database_hdf5.hpp"

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "io/hdf5_file.hpp"
#include "io/solution_hdf5.hpp"

namespace rollsim::io {
namespace {

// Which build wrote the file: only the same build continues a checkpoint bit for bit.
const char* const kBuild = "rollsim " ROLLSIM_VERSION ", compiler " __VERSION__;
const char* const kDatabaseKind = "aero-database";
const char* const kCheckpointKind = "rollsim database checkpoint";

constexpr double kNone = std::numeric_limits<double>::quiet_NaN();

double or_none(const std::optional<double>& x) { return x ? *x : kNone; }

std::optional<double> unless_none(double x) {
  return std::isnan(x) ? std::nullopt : std::optional<double>(x);
}

using flow::DatabasePoint;

struct RealColumn {
  const char* name;
  double (*get)(const DatabasePoint&);
  void (*set)(DatabasePoint&, double);
};

struct IntegerColumn {
  const char* name;
  long (*get)(const DatabasePoint&);
  void (*set)(DatabasePoint&, long);
  long max;  // values are in [0, max]
};

const RealColumn kRealColumns[] = {
    {"phi_deg",
     [](const DatabasePoint& p) { return p.phi_deg; },
     [](DatabasePoint& p, double v) { p.phi_deg = v; }},
    {"delta_deg",
     [](const DatabasePoint& p) { return p.delta_deg; },
     [](DatabasePoint& p, double v) { p.delta_deg = v; }},
    {"CL",
     [](const DatabasePoint& p) { return p.forces.CL; },
     [](DatabasePoint& p, double v) { p.forces.CL = v; }},
    {"CD",
     [](const DatabasePoint& p) { return p.forces.CD; },
     [](DatabasePoint& p, double v) { p.forces.CD = v; }},
    {"CY",
     [](const DatabasePoint& p) { return p.forces.CY; },
     [](DatabasePoint& p, double v) { p.forces.CY = v; }},
    {"CX",
     [](const DatabasePoint& p) { return p.forces.body_force[0]; },
     [](DatabasePoint& p, double v) { p.forces.body_force[0] = v; }},
    {"CY_body",
     [](const DatabasePoint& p) { return p.forces.body_force[1]; },
     [](DatabasePoint& p, double v) { p.forces.body_force[1] = v; }},
    {"CZ",
     [](const DatabasePoint& p) { return p.forces.body_force[2]; },
     [](DatabasePoint& p, double v) { p.forces.body_force[2] = v; }},
    {"Cl",
     [](const DatabasePoint& p) { return p.forces.moment[0]; },
     [](DatabasePoint& p, double v) { p.forces.moment[0] = v; }},
    {"Cm",
     [](const DatabasePoint& p) { return p.forces.moment[1]; },
     [](DatabasePoint& p, double v) { p.forces.moment[1] = v; }},
    {"Cn",
     [](const DatabasePoint& p) { return p.forces.moment[2]; },
     [](DatabasePoint& p, double v) { p.forces.moment[2] = v; }},
    {"CL_port",
     [](const DatabasePoint& p) { return p.forces.port.CL; },
     [](DatabasePoint& p, double v) { p.forces.port.CL = v; }},
    {"Cl_port",
     [](const DatabasePoint& p) { return p.forces.port.Cl; },
     [](DatabasePoint& p, double v) { p.forces.port.Cl = v; }},
    {"CL_starboard",
     [](const DatabasePoint& p) { return p.forces.starboard.CL; },
     [](DatabasePoint& p, double v) { p.forces.starboard.CL = v; }},
    {"Cl_starboard",
     [](const DatabasePoint& p) { return p.forces.starboard.Cl; },
     [](DatabasePoint& p, double v) { p.forces.starboard.Cl = v; }},
    {"residual_drop_orders",
     [](const DatabasePoint& p) { return p.residual_drop_orders; },
     [](DatabasePoint& p, double v) { p.residual_drop_orders = v; }},
};

const IntegerColumn kIntegerColumns[] = {
    {"up",
     [](const DatabasePoint& p) { return p.up ? 1L : 0L; },
     [](DatabasePoint& p, long v) { p.up = v == 1; },
     1},
    {"cycles",
     [](const DatabasePoint& p) { return static_cast<long>(p.cycles); },
     [](DatabasePoint& p, long v) { p.cycles = static_cast<int>(v); },
     std::numeric_limits<int>::max()},
    {"converged",
     [](const DatabasePoint& p) { return p.converged ? 1L : 0L; },
     [](DatabasePoint& p, long v) { p.converged = v == 1; },
     1},
};

void write_points(Hdf5File& f, const std::vector<DatabasePoint>& points) {
  f.create_group("/points");
  const std::vector<hsize_t> shape{points.size()};
  for (const RealColumn& c : kRealColumns) {
    std::vector<double> values;
    for (const DatabasePoint& p : points) values.push_back(c.get(p));
    f.write_dataset(std::string("/points/") + c.name, shape, values.data());
  }
  for (const IntegerColumn& c : kIntegerColumns) {
    std::vector<long> values;
    for (const DatabasePoint& p : points) values.push_back(c.get(p));
    f.write_dataset(std::string("/points/") + c.name, shape, values.data());
  }
  for (const flow::PointBreakdownField& b : flow::kPointBreakdownFields) {
    std::vector<double> values;
    for (const DatabasePoint& p : points) values.push_back(or_none(flow::breakdown_field(p, b)));
    f.write_dataset(std::string("/points/") + b.name, shape, values.data());
  }
}

std::vector<double> read_vector(const Hdf5File& f, const std::string& name) {
  std::vector<hsize_t> shape;
  std::vector<double> values = f.read_dataset(name, shape);
  if (shape.size() != 1) throw std::runtime_error(f.path() + ": " + name + " is not 1-D");
  return values;
}

std::vector<DatabasePoint> read_points(const Hdf5File& f) {
  const std::size_t n = read_vector(f, "/points/phi_deg").size();
  std::vector<DatabasePoint> points(n);
  const auto require_length = [&](const std::string& name, const std::vector<hsize_t>& shape) {
    if (shape != std::vector<hsize_t>{n}) {
      throw std::runtime_error(f.path() + ": " + name + " does not have the shape [" +
                               std::to_string(n) + "] of /points/phi_deg");
    }
  };
  for (const RealColumn& c : kRealColumns) {
    const std::string name = std::string("/points/") + c.name;
    std::vector<hsize_t> shape;
    const std::vector<double> values = f.read_dataset(name, shape);
    require_length(name, shape);
    for (std::size_t i = 0; i < n; ++i) c.set(points[i], values[i]);
  }
  for (const IntegerColumn& c : kIntegerColumns) {
    const std::string name = std::string("/points/") + c.name;
    std::vector<hsize_t> shape;
    const std::vector<long> values = f.read_long_dataset(name, shape);
    require_length(name, shape);
    for (std::size_t i = 0; i < n; ++i) {
      if (values[i] < 0 || values[i] > c.max) {
        throw std::runtime_error(f.path() + ": " + name + "[" + std::to_string(i) + "] " +
                                 std::to_string(values[i]) + " is not in [0, " +
                                 std::to_string(c.max) + "]");
      }
      c.set(points[i], values[i]);
    }
  }
  for (const flow::PointBreakdownField& b : flow::kPointBreakdownFields) {
    const std::string name = std::string("/points/") + b.name;
    if (!flow::is_primary(b) && !f.has_object(name)) continue;  // none, as in older files
    std::vector<hsize_t> shape;
    const std::vector<double> values = f.read_dataset(name, shape);
    require_length(name, shape);
    for (std::size_t i = 0; i < n; ++i) {
      flow::breakdown_field(points[i], b) = unless_none(values[i]);
    }
  }
  return points;
}

void write_fit(Hdf5File& f, const dynamics::DampedFit& fit) {
  f.write_attribute("/", "free_decay_phi_eq_deg", fit.phi_eq_deg);
  f.write_attribute("/", "free_decay_amplitude_deg", fit.amplitude_deg);
  f.write_attribute("/", "free_decay_frequency", fit.frequency);
  f.write_attribute("/", "free_decay_damping", fit.damping);
  f.write_attribute("/", "free_decay_phase", fit.phase);
  f.write_attribute("/", "free_decay_r_squared", fit.r_squared);
  f.write_attribute("/", "free_decay_phi_eq_stderr", fit.phi_eq_stderr);
  f.write_attribute("/", "free_decay_damping_stderr", fit.damping_stderr);
  f.write_attribute("/", "free_decay_rms_residual_deg", fit.rms_residual_deg);
  f.write_attribute("/", "free_decay_iterations", static_cast<long>(fit.iterations));
}

dynamics::DampedFit read_fit(const Hdf5File& f) {
  dynamics::DampedFit fit;
  fit.phi_eq_deg = f.read_double_attribute("/", "free_decay_phi_eq_deg");
  fit.amplitude_deg = f.read_double_attribute("/", "free_decay_amplitude_deg");
  fit.frequency = f.read_double_attribute("/", "free_decay_frequency");
  fit.damping = f.read_double_attribute("/", "free_decay_damping");
  fit.phase = f.read_double_attribute("/", "free_decay_phase");
  fit.r_squared = f.read_double_attribute("/", "free_decay_r_squared");
  fit.phi_eq_stderr = f.read_double_attribute("/", "free_decay_phi_eq_stderr");
  fit.damping_stderr = f.read_double_attribute("/", "free_decay_damping_stderr");
  fit.rms_residual_deg = f.read_double_attribute("/", "free_decay_rms_residual_deg");
  fit.iterations = static_cast<int>(f.read_long_attribute("/", "free_decay_iterations"));
  return fit;
}

void write_damping(Hdf5File& f, const std::optional<flow::RollDamping>& damping) {
  f.write_attribute("/", "damping", damping ? 1L : 0L);
  if (!damping) return;
  const flow::RollDamping& d = *damping;
  f.write_attribute("/", "clp", d.clp);
  f.write_attribute("/", "cl0", d.cl0);
  f.write_attribute("/", "cl_phi", d.cl_phi);
  f.write_attribute("/", "clp_r_squared", d.r_squared);
  f.write_attribute("/", "clp_samples", static_cast<long>(d.samples));
  f.write_attribute("/", "predicted_frequency", or_none(d.predicted_frequency));
  f.write_attribute("/", "clp_free_decay", or_none(d.clp_free_decay));
  f.write_attribute("/", "free_decay_fit", d.free_decay_fit ? 1L : 0L);
  if (d.free_decay_fit) write_fit(f, *d.free_decay_fit);
}

bool read_flag(const Hdf5File& f, const std::string& name) {
  const long flag = f.read_long_attribute("/", name);
  if (flag != 0 && flag != 1) throw std::runtime_error(f.path() + ": /@" + name + " is not 0 or 1");
  return flag == 1;
}

std::optional<flow::RollDamping> read_damping(const Hdf5File& f) {
  if (!read_flag(f, "damping")) return std::nullopt;
  flow::RollDamping d;
  d.clp = f.read_double_attribute("/", "clp");
  d.cl0 = f.read_double_attribute("/", "cl0");
  d.cl_phi = f.read_double_attribute("/", "cl_phi");
  d.r_squared = f.read_double_attribute("/", "clp_r_squared");
  d.samples = static_cast<int>(f.read_long_attribute("/", "clp_samples"));
  d.predicted_frequency = unless_none(f.read_double_attribute("/", "predicted_frequency"));
  d.clp_free_decay = unless_none(f.read_double_attribute("/", "clp_free_decay"));
  if (read_flag(f, "free_decay_fit")) d.free_decay_fit = read_fit(f);
  return d;
}

void write_vector(Hdf5File& f, const std::string& name, const std::vector<double>& values) {
  f.write_dataset(name, {values.size()}, values.data());
}

void write_table(Hdf5File& f, const dynamics::AeroTable& t) {
  f.create_group("/table");
  write_vector(f, "/table/phi_deg", t.phi_deg);
  f.write_attribute("/table", "clp", t.clp);
  for (const auto& [name, branch] : {std::pair{"up", &t.up}, std::pair{"down", &t.down}}) {
    const std::string group = std::string("/table/") + name;
    f.create_group(group);
    write_vector(f, group + "/cl", branch->cl);
    write_vector(f, group + "/cl_delta", branch->cl_delta);
  }
}

void require_kind(const Hdf5File& f, const std::string& kind) {
  const std::string stored = f.read_string_attribute("/", "kind");
  if (stored != kind) {
    throw std::runtime_error(f.path() + ": the file is a '" + stored + "', not a '" + kind + "'");
  }
}

}  // namespace

void write_aero_database(const std::string& path,
                         const flow::AeroDatabase& database,
                         const std::string& case_json) {
  const dynamics::AeroTable table = flow::table_of(database);
  write_hdf5_atomically(path, kAeroDatabaseLayoutVersion, kDatabaseKind, [&](Hdf5File& f) {
    f.write_attribute("/", "case", case_json);
    f.write_attribute("/", "build", std::string(kBuild));
    f.write_attribute("/", "alpha_deg", database.alpha_deg);
    f.write_attribute("/", "mach", database.mach);
    write_damping(f, database.damping);
    write_vector(f, "/phi_deg", database.phi_deg);
    write_vector(f, "/delta_deg", database.delta_deg);
    write_points(f, database.points);
    write_table(f, table);
  });
}

AeroDatabaseFile read_aero_database(const std::string& path) {
  const Hdf5File f = Hdf5File::open_read_only(path);
  f.require_layout_version("aero database", kAeroDatabaseLayoutVersion);
  require_kind(f, kDatabaseKind);
  AeroDatabaseFile file;
  file.case_json = f.read_string_attribute("/", "case");
  flow::AeroDatabase& db = file.database;
  db.alpha_deg = f.read_double_attribute("/", "alpha_deg");
  db.mach = f.read_double_attribute("/", "mach");
  db.damping = read_damping(f);
  db.phi_deg = read_vector(f, "/phi_deg");
  db.delta_deg = read_vector(f, "/delta_deg");
  db.points = read_points(f);
  return file;
}

void write_database_checkpoint(const std::string& path,
                               const CheckpointMeta& meta,
                               const flow::DatabaseBuilder::State& state) {
  write_hdf5_atomically(path, kDatabaseCheckpointLayoutVersion, kCheckpointKind, [&](Hdf5File& f) {
    f.write_attribute("/", "fingerprint", meta.fingerprint);
    f.write_attribute("/", "run_id", meta.run_id);
    f.write_attribute("/", "case", meta.case_json);
    f.write_attribute("/", "build", std::string(kBuild));
    f.write_attribute(
        "/", "items_done", static_cast<long>(state.points.size() + (state.damping ? 1 : 0)));
    write_damping(f, state.damping);
    write_points(f, state.points);
    write_cons_dataset(f, "/restart", state.restart);
  });
}

DatabaseCheckpoint read_database_checkpoint(const std::string& path) {
  const Hdf5File f = Hdf5File::open_read_only(path);
  f.require_layout_version("database checkpoint", kDatabaseCheckpointLayoutVersion);
  require_kind(f, kCheckpointKind);
  DatabaseCheckpoint c;
  c.meta.fingerprint = f.read_string_attribute("/", "fingerprint");
  c.meta.run_id = f.read_string_attribute("/", "run_id");
  c.meta.case_json = f.read_string_attribute("/", "case");
  c.state.damping = read_damping(f);
  c.state.points = read_points(f);
  c.state.restart = read_cons_dataset(f, "/restart");
  return c;
}

}  // namespace rollsim::io
