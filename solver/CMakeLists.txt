# SPDX-License-Identifier: MIT
# rollsim_numerics: the numerics (no JSON, no HDF5). rollsim_io: files. rollsim: the command line.
add_library(rollsim_numerics
  bc/boundaries.cpp
  case/case.cpp
  dynamics/equilibrium.cpp
  dynamics/level2.cpp
  dynamics/roll.cpp
  dynamics/schedule.cpp
  flow/aero_database.cpp
  flow/breakdown.cpp
  flow/flow_level.cpp
  flow/forces.cpp
  flow/residual.cpp
  flow/simulation.cpp
  flow/steady.cpp
  flow/vortex_fields.cpp
  grid/block.cpp
  grid/coarsening.cpp
  grid/body.cpp
  grid/c_o_grid.cpp
  grid/deformation.cpp
  grid/grid_motion.cpp
  grid/grid_spec.cpp
  grid/metrics.cpp
  grid/quality.cpp
  grid/stretching.cpp
  time/anderson.cpp
  time/dual_time.cpp
  time/lu_sgs.cpp
  time/multigrid.cpp
  time/residual_smoothing.cpp
  time/rk5.cpp
)
target_include_directories(rollsim_numerics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rollsim_numerics
  PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE rollsim_warnings)
if(ROLLSIM_SANITIZE)
  # Use-after-scope checking poisons and unpoisons every small Eigen temporary of the flux
  # kernels: it made the numerics 4 times slower and their build twice as long under the
  # sanitizers. Heap and stack bounds, leaks and undefined behaviour stay checked here, and
  # all other code keeps the scope check.
  target_compile_options(rollsim_numerics PRIVATE -fno-sanitize-address-use-after-scope)
endif()

add_library(rollsim_io
  case/case_json.cpp
  io/aero_database_hdf5.cpp
  io/atomic_file.cpp
  io/checkpoint.cpp
  io/database_points_csv.cpp
  io/flow_vts.cpp
  io/grid_hdf5.cpp
  io/hdf5_file.cpp
  io/history_file.cpp
  io/plot3d.cpp
  io/pvd_collection.cpp
  io/sha256.cpp
  io/solution_hdf5.cpp
  io/vtk_writer.cpp
  run/level2_run.cpp
  run/run_loop.cpp
  run/steady_restart.cpp
)
target_include_directories(rollsim_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_link_libraries(rollsim_io
  PUBLIC rollsim_numerics ${HDF5_C_LIBRARIES} nlohmann_json::nlohmann_json
  PRIVATE OpenSSL::Crypto
  PRIVATE rollsim_warnings)
# Named in every checkpoint's `build` attribute.
target_compile_definitions(rollsim_io PRIVATE ROLLSIM_VERSION="${PROJECT_VERSION}")

add_executable(rollsim
  app/case_file.cpp
  app/database_command.cpp
  app/grid_command.cpp
  app/main.cpp
  app/run_command.cpp
  app/steady_command.cpp
)
target_link_libraries(rollsim PRIVATE rollsim_io CLI11::CLI11 rollsim_warnings)
