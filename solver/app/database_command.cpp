// SPDX-License-Identifier: MIT
#include "app/database_command.hpp"

#include <omp.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/case_file.hpp"
#include "case/case_json.hpp"
#include "dynamics/level2.hpp"
#include "flow/aero_database.hpp"
#include "io/aero_database_hdf5.hpp"
#include "io/atomic_file.hpp"
#include "io/database_points_csv.hpp"

namespace rollsim::app {
namespace {

struct DatabaseOptions {
  std::string case_file;
  std::string out;
  std::optional<std::string> preset;
  std::optional<double> phi_step_deg;
  std::optional<std::string> deltas;
  std::vector<std::string> overrides;
  bool resume = false;
  std::string run_id;
};

volatile std::sig_atomic_t g_stop_signal = 0;

// C linkage ignores namespaces: the name differs from the run command's handler.
extern "C" void request_database_stop(int signal) { g_stop_signal = signal; }

class Clock {
 public:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// "-5,0,5" as a JSON array of numbers.
nlohmann::json number_list(const std::string& text) {
  nlohmann::json list = nlohmann::json::array();
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find(',', begin), text.size());
    const std::string item = text.substr(begin, end - begin);
    double value = 0.0;
    const std::from_chars_result r = std::from_chars(item.data(), item.data() + item.size(), value);
    if (item.empty() || r.ec != std::errc() || r.ptr != item.data() + item.size()) {
      throw std::invalid_argument("--deltas: '" + item + "' is not a number");
    }
    list.push_back(value);
    begin = end + 1;
  }
  return list;
}

// The case file (or the defaults) with the flags applied through the same parser, so a flag's
// value is checked like the file's and named by its case path.
CaseSpec resolve_case(const DatabaseOptions& o) {
  nlohmann::json j = read_case_json(o.case_file);
  apply_overrides(j, o.overrides);
  if (o.preset) set_path(j, "grid.preset", *o.preset);
  if (o.phi_step_deg) set_path(j, "database.phi_step_deg", *o.phi_step_deg);
  if (o.deltas) set_path(j, "database.delta_deg", number_list(*o.deltas));
  return parse_case(j);
}

std::string number(double value) {
  char text[32];
  return {text, std::to_chars(text, text + sizeof text, value).ptr};
}

nlohmann::json optional_json(const std::optional<double>& x) {
  return x ? nlohmann::json(*x) : nlohmann::json(nullptr);
}

void write_text(const std::string& path, const std::string& text) {
  io::write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp);
    out << text << '\n';
    out.flush();
    if (!out) throw std::runtime_error(path + ": cannot write");
  });
}

std::string breakdown_text(const std::optional<double>& x) {
  return x ? number(std::round(*x * 1000.0) / 1000.0) : "-";
}

// The wall time of the steady points solved so far (not the turning points, which are copies).
struct Pace {
  double steady_s = 0.0;
  int solved = 0;

  double seconds_left(int points_left) const {
    return solved == 0 ? 0.0 : points_left * steady_s / solved;
  }
};

void print_point(const flow::DatabaseBuilder& b, double wall_s, double left_s) {
  const flow::DatabasePoint& p = b.state().points.back();
  std::printf(
      "item %3d/%d  %-4s  delta %+5.2f  phi %+7.2f  Cl %+.4e  cycles %4d  drop %5.2f%s  "
      "breakdown port %s starboard %s  %.0f s, ~%.0f s left for the points\n",
      b.items_done(),
      b.items_total(),
      p.up ? "up" : "down",
      p.delta_deg,
      p.phi_deg,
      p.forces.Cl(),
      p.cycles,
      p.residual_drop_orders,
      p.converged ? "" : " (not converged)",
      breakdown_text(p.breakdown_port.reversed_flow_x).c_str(),
      breakdown_text(p.breakdown_starboard.reversed_flow_x).c_str(),
      wall_s,
      left_s);
}

void print_damping(const flow::DatabaseBuilder& b, double wall_s) {
  const flow::RollDamping& d = *b.state().damping;
  std::printf("item %3d/%d  damping  C_lp %+.4e (R^2 %.4f, %d samples)  C_l,phi %+.4e",
              b.items_done(),
              b.items_total(),
              d.clp,
              d.r_squared,
              d.samples,
              d.cl_phi);
  if (d.clp_free_decay) {
    std::printf(
        "  free decay C_lp %+.4e (omega %.4f", *d.clp_free_decay, d.free_decay_fit->frequency);
    if (d.predicted_frequency) {
      std::printf(", predicted %.4f)", *d.predicted_frequency);
    } else {
      std::printf(", no oscillation predicted)");
    }
  }
  std::printf("  %.0f s\n", wall_s);
}

flow::DatabaseBuilder start_or_resume(const CaseSpec& spec,
                                      const DatabaseOptions& o,
                                      const std::string& checkpoint) {
  const bool exists = std::filesystem::exists(checkpoint);
  if (!o.resume) {
    if (exists) {
      throw std::runtime_error(o.out +
                               " already holds a database checkpoint: use --resume, or "
                               "another --out");
    }
    return flow::DatabaseBuilder(spec);
  }
  if (!exists) {
    std::printf("database: no checkpoint in %s, starting\n", o.out.c_str());
    return flow::DatabaseBuilder(spec);
  }
  io::DatabaseCheckpoint c = io::read_database_checkpoint(checkpoint);
  if (c.meta.fingerprint != run_fingerprint(spec)) {
    throw std::runtime_error(checkpoint +
                             ": the checkpoint belongs to another case; use a new --out or the "
                             "case it was made with");
  }
  flow::DatabaseBuilder b = flow::DatabaseBuilder::resume(spec, std::move(c.state));
  std::printf("database: resuming after item %d/%d\n", b.items_done(), b.items_total());
  return b;
}

int run_database(const DatabaseOptions& o) {
  const Clock clock;
  const CaseSpec spec = resolve_case(o);
  std::filesystem::create_directories(o.out);
  const std::string checkpoint = o.out + "/checkpoint.h5";
  const io::CheckpointMeta meta{to_json(spec).dump(), run_fingerprint(spec), o.run_id};
  std::signal(SIGTERM, request_database_stop);
  std::signal(SIGINT, request_database_stop);
  flow::DatabaseBuilder builder = start_or_resume(spec, o, checkpoint);
  const DatabaseSettings& d = spec.database;
  std::printf(
      "database: %s, %s grid, phi %g..%g deg step %g, deltas %s deg, %d items, %d threads\n",
      spec.name.c_str(),
      spec.grid.preset.c_str(),
      d.phi_min_deg,
      d.phi_max_deg,
      d.phi_step_deg,
      nlohmann::json(d.delta_deg).dump().c_str(),
      builder.items_total(),
      omp_get_max_threads());
  std::fflush(stdout);

  Pace pace;
  const auto print_line = [](const std::string& line) {
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  };
  while (!builder.finished() && g_stop_signal == 0) {
    const Clock item;
    const bool steady = builder.items_done() + 1 < builder.items_total();
    builder.next(print_line);
    if (steady) {
      const flow::DatabasePoint& p = builder.state().points.back();
      if (p.up || p.phi_deg != d.phi_max_deg) {
        pace.steady_s += item.seconds();
        ++pace.solved;
      }
      print_point(builder,
                  clock.seconds(),
                  pace.seconds_left(builder.items_total() - 1 - builder.items_done()));
    } else {
      print_damping(builder, clock.seconds());
    }
    std::fflush(stdout);
    io::write_database_checkpoint(checkpoint, meta, builder.state());
  }
  if (!builder.finished()) {
    std::printf("database: stopped by signal %d after item %d/%d; --resume continues\n",
                static_cast<int>(g_stop_signal),
                builder.items_done(),
                builder.items_total());
    return 128 + static_cast<int>(g_stop_signal);
  }

  const flow::AeroDatabase db = builder.result();
  const dynamics::AeroTable table = flow::table_of(db);
  io::write_aero_database(o.out + "/database.h5", db, meta.case_json);
  io::write_database_points_csv(o.out + "/points.csv", db.points);
  write_text(o.out + "/table.json", to_json(table).dump(2));

  // What the table says, before anyone flies it: where the sweeps differ, and where the wing
  // can rest at each deflection of the database.
  const double tolerance = spec.model.hysteresis_tolerance;
  nlohmann::json loops = nlohmann::json::array();
  for (const dynamics::HysteresisLoop& loop : dynamics::hysteresis_loops(table, tolerance)) {
    std::printf("database: hysteresis loop from phi %g to %g deg, |C_l up - down| up to %.3e\n",
                loop.phi_low_deg,
                loop.phi_high_deg,
                loop.max_cl_difference);
    loops.push_back(to_json(loop));
  }
  if (loops.empty()) {
    std::printf("database: no hysteresis: the sweeps agree to %g in C_l\n", tolerance);
  }
  nlohmann::json equilibria = nlohmann::json::object();
  for (double delta : db.delta_deg) {
    nlohmann::json at_delta = nlohmann::json::array();
    for (const dynamics::StaticEquilibrium& e :
         dynamics::static_equilibria(table, delta, tolerance)) {
      const std::string branch(dynamics::branch_name(e.branch));
      std::printf(
          "database: delta %+g deg: %-7s equilibrium at phi %+7.2f deg, dC_l/dphi %+.4f, %s%s\n",
          delta,
          branch.c_str(),
          e.phi_deg,
          e.slope_per_rad,
          e.stable ? "stable" : "unstable",
          e.branch_only ? ", on this branch only" : "");
      at_delta.push_back(to_json(e));
    }
    equilibria[number(delta)] = at_delta;
  }

  const flow::RollDamping& damping = *db.damping;
  const nlohmann::json result = {
      {"case", spec.name},
      {"run_fingerprint", meta.fingerprint},
      {"points", db.points.size()},
      {"clp", damping.clp},
      {"clp_r_squared", damping.r_squared},
      {"clp_free_decay", optional_json(damping.clp_free_decay)},
      {"predicted_frequency", optional_json(damping.predicted_frequency)},
      {"free_decay_frequency",
       damping.free_decay_fit ? nlohmann::json(damping.free_decay_fit->frequency) : nullptr},
      {"phi_deg", table.phi_deg},
      {"cl_up", table.up.cl},
      {"cl_down", table.down.cl},
      {"hysteresis", loops},
      {"equilibria", equilibria},
      {"threads", omp_get_max_threads()},
      {"wall_s", clock.seconds()},
      {"out", o.out},
  };
  std::cout << result.dump() << std::endl;
  return 0;
}

}  // namespace

void add_database_command(CLI::App& app) {
  auto options = std::make_shared<DatabaseOptions>();
  CLI::App* cmd = app.add_subcommand(
      "database",
      "Build the level-2 aerodynamic database of a case: steady sweeps in roll and the roll "
      "damping");
  cmd->add_option("case", options->case_file, "case file (JSON); defaults when omitted")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", options->out, "directory: database.h5, points.csv, table.json")
      ->required();
  cmd->add_option("--grid", options->preset, "grid.preset: tiny | coarse | medium | paper | fine");
  cmd->add_option("--phi-step", options->phi_step_deg, "database.phi_step_deg [deg]");
  cmd->add_option("--deltas", options->deltas, "database.delta_deg, e.g. -5,0,5 [deg]");
  cmd->add_option("--set", options->overrides, "override a case value: path=value (repeatable)");
  cmd->add_flag("--resume", options->resume, "continue from the checkpoint in --out");
  cmd->add_option("--run-id", options->run_id, "identifier stored in the checkpoint");
  cmd->callback([options] {
    const int code = run_database(*options);
    if (code != 0) throw CLI::RuntimeError(code);
  });
}

}  // namespace rollsim::app
