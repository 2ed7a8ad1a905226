// SPDX-License-Identifier: MIT
#include "app/steady_command.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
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
#include "flow/convergence_pace.hpp"
#include "flow/steady.hpp"
#include "io/flow_vts.hpp"
#include "io/grid_hdf5.hpp"
#include "io/solution_hdf5.hpp"
#include "io/vtk_writer.hpp"
#include "run/steady_restart.hpp"

namespace rollsim::app {
namespace {

struct SteadyOptions {
  std::string case_file;
  std::string grid_file;
  std::optional<std::string> preset;
  std::optional<double> phi_deg;
  std::optional<double> delta_deg;
  std::optional<std::string> scheme;
  std::optional<std::string> smoother;
  std::optional<double> vis4;
  std::optional<int> cycles;
  std::vector<std::string> overrides;
  std::string out;
};

// The case file (or the defaults), with the flags applied through the same parser, so a flag's
// value is checked like the file's and named by its case path.
CaseSpec resolve_case(const SteadyOptions& o) {
  nlohmann::json j = read_case_json(o.case_file);
  if (o.preset) set_path(j, "grid.preset", *o.preset);
  if (o.phi_deg) set_path(j, "steady.phi_deg", *o.phi_deg);
  if (o.delta_deg) set_path(j, "steady.delta_deg", *o.delta_deg);
  if (o.scheme) set_path(j, "numerics.scheme", *o.scheme);
  if (o.smoother) set_path(j, "numerics.smoother", *o.smoother);
  if (o.vis4) set_path(j, "numerics.dissipation.vis4", *o.vis4);
  if (o.cycles) set_path(j, "steady.max_cycles", *o.cycles);
  apply_overrides(j, o.overrides);
  return parse_case(j);
}

nlohmann::json optional_x(const std::optional<double>& x) {
  return x ? nlohmann::json(*x) : nlohmann::json(nullptr);
}

nlohmann::json breakdown_json(const flow::BreakdownCriteria& x) {
  nlohmann::json j;
  for (const flow::BreakdownCriterion& c : flow::kBreakdownCriteria) j[c.name] = optional_x(x.*c.x);
  return j;
}

// The core line of one side, station by station, for scripts/plot_core.py.
void write_core_csv(const std::string& path, const flow::SideBreakdown& side) {
  std::ofstream csv(path);
  csv << "x,y,z,axial_velocity,total_pressure_loss,helicity,core_radius\n";
  csv.precision(10);
  for (const flow::CoreSample& c : side.core) {
    csv << c.position.x() << "," << c.position.y() << "," << c.position.z() << ","
        << c.axial_velocity << "," << c.total_pressure_loss << "," << c.helicity << "," << c.radius
        << "\n";
  }
  if (!csv) throw std::runtime_error(path + ": cannot write");
}

void write_convergence_csv(const std::string& path, const flow::SteadyOutcome& out) {
  std::ofstream csv(path);
  csv << "cycle,residual,CL,Cl\n";
  csv.precision(10);
  for (const flow::CycleRecord& r : out.history) {
    csv << r.cycle << "," << r.residual << "," << r.CL << "," << r.Cl << "\n";
  }
  if (!csv) throw std::runtime_error(path + ": cannot write");
}

int run_steady(const SteadyOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  CaseSpec spec = resolve_case(o);
  std::unique_ptr<flow::SteadySolver> solver;
  if (!o.grid_file.empty()) {
    io::GridFile g = io::read_grid_hdf5(o.grid_file);
    spec.steady.delta_deg = g.delta_deg;  // the file's nodes carry their own deflection
    solver = std::make_unique<flow::SteadySolver>(spec, g.grid.topology, std::move(g.grid.nodes));
  } else {
    solver = std::make_unique<flow::SteadySolver>(spec);
  }
  if (const std::optional<io::SolutionFile> restart = run::read_steady_restart(spec.steady)) {
    solver->set_state(restart->U);
    std::printf(
        "steady: restarting from %s (%ld cycles)\n", spec.steady.restart.c_str(), restart->cycles);
  }
  const grid::CoGridTopology& t = solver->finest().block.topology;
  std::printf(
      "steady: %s grid %d x %d x %d, %d multigrid levels, %s, phi %g deg, delta %g deg, "
      "%d threads\n",
      spec.grid.preset.c_str(),
      t.ni,
      t.nj,
      t.nk,
      solver->levels(),
      to_json(spec)["numerics"]["scheme"].get<std::string>().c_str(),
      spec.steady.phi_deg,
      spec.steady.delta_deg,
      omp_get_max_threads());
  std::fflush(stdout);

  const int every = spec.output.progress_every;
  flow::ConvergencePace pace;
  const flow::SteadyOutcome out = solver->solve([&](const flow::CycleRecord& r) {
    const double drop = r.drop_orders;
    const double s = elapsed();
    pace.add(s, drop);
    if (r.cycle % every != 0 && r.cycle != 1) return;
    std::printf(
        "cycle %5d/%d  residual %.3e  drop %.2f/%.1f  CL %.5f  Cl %+.3e  %.1f s, ~%.0f s left\n",
        r.cycle,
        spec.steady.max_cycles,
        r.residual,
        drop,
        spec.steady.residual_drop,
        r.CL,
        r.Cl,
        s,
        pace.seconds_left(spec.steady.residual_drop, spec.steady.max_cycles - r.cycle));
    std::fflush(stdout);
  });
  const flow::ForceCoefficients& f = out.forces;
  const flow::VortexBreakdown b = solver->breakdown();

  nlohmann::json result = {
      {"case", spec.name},
      {"case_fingerprint", case_fingerprint(spec)},
      {"grid", {t.ni, t.nj, t.nk}},
      {"phi_deg", spec.steady.phi_deg},
      {"delta_deg", spec.steady.delta_deg},
      {"CL", f.CL},
      {"CD", f.CD},
      {"CY", f.CY},
      {"CX", f.body_force.x()},
      {"CZ", f.body_force.z()},
      {"Cl", f.Cl()},
      {"Cm", f.Cm()},
      {"Cn", f.Cn()},
      {"CL_port", f.port.CL},
      {"CL_starboard", f.starboard.CL},
      {"Cl_port", f.port.Cl},
      {"Cl_starboard", f.starboard.Cl},
      {"breakdown_port_x", optional_x(b.port.criteria.reversed_flow_x)},
      {"breakdown_starboard_x", optional_x(b.starboard.criteria.reversed_flow_x)},
      {"breakdown",
       {{"port", breakdown_json(b.port.criteria)},
        {"starboard", breakdown_json(b.starboard.criteria)}}},
      {"cycles", out.cycles},
      {"converged", out.converged},
      {"residual_drop_orders", out.residual_drop_orders},
      {"levels", solver->levels()},
      {"threads", omp_get_max_threads()},
  };
  if (!o.out.empty()) {
    std::filesystem::create_directories(o.out);
    const std::string solution = o.out + "/solution.h5";
    io::write_solution_hdf5(solution,
                            {to_json(spec).dump(),
                             case_fingerprint(spec),
                             out.cycles,
                             out.residual_drop_orders,
                             solver->finest().block.nodes,
                             solver->state()});
    const flow::FlowLevel& L = solver->finest();
    const Array3<double> cp =
        flow::surface_pressure_coefficient(L.block, L.bc, L.W, L.gas, L.free_stream.p());
    io::write_vtk_surface(o.out + "/surface_cp.vtk", L.block.nodes, t, &cp);
    io::write_flow_vts(o.out + "/solution.vts", L);
    write_convergence_csv(o.out + "/convergence.csv", out);
    write_core_csv(o.out + "/core_port.csv", b.port);
    write_core_csv(o.out + "/core_starboard.csv", b.starboard);
    result["out"] = o.out;
  }
  result["wall_s"] = elapsed();
  std::cout << result.dump() << std::endl;
  return 0;
}

}  // namespace

void add_steady_command(CLI::App& app) {
  auto options = std::make_shared<SteadyOptions>();
  CLI::App* cmd = app.add_subcommand("steady", "Converge the steady flow of a case");
  cmd->add_option("case", options->case_file, "case file (JSON); defaults when omitted")
      ->check(CLI::ExistingFile);
  cmd->add_option("--grid", options->grid_file, "grid file (HDF5 from `rollsim grid`)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--preset", options->preset, "grid.preset");
  cmd->add_option("--phi", options->phi_deg, "steady.phi_deg: roll angle [deg]");
  cmd->add_option("--delta", options->delta_deg, "steady.delta_deg: elevon deflection [deg]");
  cmd->add_option("--scheme", options->scheme, "numerics.scheme: jst | roe-muscl | jst-matrix");
  cmd->add_option("--smoother", options->smoother, "numerics.smoother: rk5 | lu-sgs");
  cmd->add_option("--vis4", options->vis4, "numerics.dissipation.vis4");
  cmd->add_option("--cycles", options->cycles, "steady.max_cycles");
  cmd->add_option("--set", options->overrides, "override a case value: path=value (repeatable)");
  cmd->add_option(
      "--out", options->out, "directory for solution.h5, surface_cp.vtk, convergence.csv");
  cmd->callback([options] {
    const int code = run_steady(*options);
    if (code != 0) throw CLI::RuntimeError(code);
  });
}

}  // namespace rollsim::app
