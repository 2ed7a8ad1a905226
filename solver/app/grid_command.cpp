// SPDX-License-Identifier: MIT
#include "app/grid_command.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "grid/c_o_grid.hpp"
#include "grid/deformation.hpp"
#include "grid/metrics.hpp"
#include "grid/quality.hpp"
#include "io/grid_hdf5.hpp"
#include "io/plot3d.hpp"
#include "io/vtk_writer.hpp"

namespace rollsim::app {
namespace {

struct GridOptions {
  std::string preset = "paper";
  std::vector<int> dims;
  double delta_deg = 0.0;
  double farfield = 0.0;
  double wake = 0.0;
  double wall_spacing = 0.0;
  std::string out;
  std::string vtk_dir;
  std::string plot3d;
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

nlohmann::json summary_json(const GridOptions& o,
                            const grid::CoGrid& g,
                            const grid::GridQuality& q) {
  const grid::CoGridTopology& t = g.topology;
  return {{"preset", o.preset},
          {"dims", {t.ni, t.nj, t.nk}},
          {"ni_wing", g.spec.ni_wing},
          {"delta_deg", o.delta_deg},
          {"cells", q.cells},
          {"volume_min", q.volume_min},
          {"volume_max", q.volume_max},
          {"volume_sum", q.volume_sum},
          {"nonpositive_volumes", q.nonpositive_volumes},
          {"skewness_max", q.skewness_max},
          {"aspect_ratio_max", q.aspect_ratio_max},
          {"wall_spacing_min", q.wall_spacing_min},
          {"wall_spacing_max", q.wall_spacing_max},
          {"degenerate_faces", q.degenerate_faces},
          {"closure_error_max", q.closure_error_max},
          {"farfield_distance", q.farfield_distance},
          {"outflow_distance", q.outflow_distance},
          {"cut_cells", t.cut_cells}};
}

void print_summary(const grid::CoGrid& g, const grid::GridQuality& q, double delta_deg) {
  const grid::CoGridTopology& t = g.topology;
  std::printf(
      "grid: %d x %d x %d points (%d from apex to trailing edge), %ld cells, delta %g deg\n",
      t.ni,
      t.nj,
      t.nk,
      t.i_trailing_edge + 1,
      q.cells,
      delta_deg);
  std::printf(
      "grid: cell volumes %.3g .. %.3g, %ld non-positive; skewness <= %.3f, aspect ratio <= %.0f\n",
      q.volume_min,
      q.volume_max,
      q.nonpositive_volumes,
      q.skewness_max,
      q.aspect_ratio_max);
  std::printf("grid: wall spacing %.3g .. %.3g; far field %.2f and outflow %.2f root chords away\n",
              q.wall_spacing_min,
              q.wall_spacing_max,
              q.farfield_distance,
              q.outflow_distance);
  std::printf(
      "grid: %ld zero-area faces (apex line), %d wake-cut cells per side, closure error %.1e\n",
      q.degenerate_faces,
      t.cut_cells,
      q.closure_error_max);
  std::fflush(stdout);
}

int run_grid(const GridOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  grid::GridSpec spec = grid::grid_preset(o.preset);
  if (!o.dims.empty()) grid::set_dims(spec, o.dims[0], o.dims[1], o.dims[2]);
  if (o.farfield > 0.0) spec.farfield_upstream = o.farfield;
  if (o.wake > 0.0) spec.wake_length = o.wake;
  if (o.wall_spacing > 0.0) spec.wall_spacing = o.wall_spacing;
  grid::validate(spec);

  io::GridFile file{grid::generate_c_o_grid(spec), grid::ElevonSpec{}, o.delta_deg};
  const double generate_s = seconds_since(start);
  double deform_s = 0.0;
  if (o.delta_deg != 0.0) {
    const grid::ElevonDeformation deformation(file.grid, file.elevon);
    const auto t0 = std::chrono::steady_clock::now();
    Array3<Vec3> deformed;
    deformation.deform(o.delta_deg, deformed);
    deform_s = seconds_since(t0);
    file.grid.nodes = std::move(deformed);
  }
  const grid::Metrics metrics = grid::compute_metrics(file.grid.nodes);
  const grid::GridQuality quality =
      grid::assess_quality(file.grid.nodes, metrics, file.grid.topology);

  print_summary(file.grid, quality, o.delta_deg);
  nlohmann::json summary = summary_json(o, file.grid, quality);
  if (quality.nonpositive_volumes > 0) {
    summary["wall_s"] = seconds_since(start);
    std::cout << summary.dump() << std::endl;
    std::cerr << "rollsim grid: " << quality.nonpositive_volumes
              << " cells have non-positive volume; no file written\n";
    return 1;
  }
  io::write_grid_hdf5(o.out, file);
  std::cout << "grid: wrote " << o.out << "\n";
  if (!o.vtk_dir.empty()) {
    std::filesystem::create_directories(o.vtk_dir);
    const std::string volume = o.vtk_dir + "/grid_volume.vtk";
    const std::string surface = o.vtk_dir + "/grid_surface.vtk";
    io::write_vtk_volume(volume, file.grid.nodes, metrics.volume);
    io::write_vtk_surface(surface, file.grid.nodes, file.grid.topology);
    std::cout << "grid: wrote " << volume << " and " << surface << "\n";
  }
  if (!o.plot3d.empty()) {
    io::write_plot3d(o.plot3d, {&file.grid.nodes});
    std::cout << "grid: wrote " << o.plot3d << "\n";
  }
  summary["generate_s"] = generate_s;
  summary["deform_s"] = deform_s;
  summary["wall_s"] = seconds_since(start);
  std::cout << summary.dump() << std::endl;
  return 0;
}

}  // namespace

void add_grid_command(CLI::App& app) {
  auto options = std::make_shared<GridOptions>();
  CLI::App* cmd =
      app.add_subcommand("grid", "Generate the C-O grid about the delta wing with sting");
  cmd->add_option("--preset", options->preset, "fine | paper | medium | coarse | tiny")
      ->check(CLI::IsMember(grid::grid_preset_names()))
      ->capture_default_str();
  cmd->add_option("--dims", options->dims, "points NI,NJ,NK (NJ = 4q + 1), overriding the preset")
      ->delimiter(',')
      ->expected(3);
  cmd->add_option("--delta", options->delta_deg, "asymmetric elevon deflection [deg]")
      ->check(CLI::Range(-30.0, 30.0));
  cmd->add_option("--farfield", options->farfield, "far-field distance upstream of the apex [c_r]");
  cmd->add_option("--wake", options->wake, "outflow distance behind the trailing edge [c_r]");
  cmd->add_option(
      "--wall-spacing", options->wall_spacing, "first cell height at the trailing edge");
  cmd->add_option("--out", options->out, "grid file (HDF5)")->required();
  cmd->add_option("--vtk", options->vtk_dir, "directory for VTK volume and surface files");
  cmd->add_option("--plot3d", options->plot3d, "PLOT3D grid file (multi-block, binary, whole)");
  cmd->callback([options] {
    const int rc = run_grid(*options);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace rollsim::app
