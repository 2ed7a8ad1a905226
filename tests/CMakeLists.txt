# SPDX-License-Identifier: MIT
include(GoogleTest)

add_executable(rollsim_solver_tests
  solver/aero_database_test.cpp
  solver/anderson_test.cpp
  solver/breakdown_test.cpp
  solver/body_test.cpp
  solver/c_o_grid_test.cpp
  solver/checkpoint_test.cpp
  solver/convergence_pace_test.cpp
  solver/database_points_csv_test.cpp
  solver/deformation_test.cpp
  solver/dual_time_test.cpp
  solver/dynamics_test.cpp
  solver/equilibrium_test.cpp
  solver/flow_test.cpp
  solver/flow_verification_test.cpp
  solver/grid_io_test.cpp
  solver/jst_matrix_test.cpp
  solver/jst_test.cpp
  solver/level2_run_test.cpp
  solver/level2_test.cpp
  solver/lu_sgs_test.cpp
  solver/metrics_test.cpp
  solver/muscl_test.cpp
  solver/residual_smoothing_test.cpp
  solver/roe_test.cpp
  solver/state_test.cpp
  solver/steady_restart_test.cpp
  solver/stretching_test.cpp
  solver/time_step_test.cpp
)
target_link_libraries(rollsim_solver_tests PRIVATE rollsim_io GTest::gtest_main rollsim_warnings)
gtest_discover_tests(rollsim_solver_tests
  EXTRA_ARGS --gtest_shuffle
  PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2"
  DISCOVERY_TIMEOUT 60)

# Coupled runs on the tiny grid, one thread each: OpenMP's barriers cost more than the work
# on so small a grid, and the thread-count independence is tested on the residual itself.
add_executable(rollsim_simulation_tests solver/simulation_test.cpp)
target_link_libraries(rollsim_simulation_tests PRIVATE rollsim_numerics GTest::gtest_main
                      rollsim_warnings)
gtest_discover_tests(rollsim_simulation_tests
  TEST_PREFIX "simulation."
  PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1"
  DISCOVERY_TIMEOUT 60)

add_executable(rollsim_case_tests solver/case_test.cpp)
target_link_libraries(rollsim_case_tests PRIVATE rollsim_io GTest::gtest_main rollsim_warnings)
# The schema test reads schema/case.schema.json from the source tree.
target_compile_definitions(rollsim_case_tests PRIVATE ROLLSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The prefix lets `ctest -R case` select them all.
gtest_discover_tests(rollsim_case_tests
  TEST_PREFIX "case."
  EXTRA_ARGS --gtest_shuffle
  DISCOVERY_TIMEOUT 60)

# The command line and the file formats, checked with tools that are not rollsim.
add_test(NAME cli.grid_summary_and_files
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/grid_cli_test.sh $<TARGET_FILE:rollsim>
          ${CMAKE_CURRENT_BINARY_DIR}/cli_grid)
add_test(NAME cli.steady_result_files_and_restart
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/steady_cli_test.sh $<TARGET_FILE:rollsim>
          ${CMAKE_CURRENT_BINARY_DIR}/cli_steady)
set_tests_properties(cli.steady_result_files_and_restart PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
add_test(NAME cli.continuation_sweeps_and_resume
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/continuation_cli_test.sh $<TARGET_FILE:rollsim>
          ${CMAKE_CURRENT_BINARY_DIR}/cli_continuation)
set_tests_properties(cli.continuation_sweeps_and_resume PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
add_test(NAME cli.fixed_phi_flies_a_point_in_time
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/fixed_phi_cli_test.sh $<TARGET_FILE:rollsim>
          ${CMAKE_CURRENT_BINARY_DIR}/cli_fixed_phi)
set_tests_properties(cli.fixed_phi_flies_a_point_in_time PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
add_test(NAME cli.solution_from_checkpoint
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/solution_from_checkpoint_cli_test.sh $<TARGET_FILE:rollsim>
          ${CMAKE_CURRENT_BINARY_DIR}/cli_solution_from_checkpoint)
set_tests_properties(cli.solution_from_checkpoint PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
add_test(NAME cli.run_restart_and_checkpoints
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_cli_test.sh $<TARGET_FILE:rollsim>
          ${CMAKE_CURRENT_BINARY_DIR}/cli_run)
set_tests_properties(cli.run_restart_and_checkpoints PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
add_test(NAME cli.database_files_and_resume
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/database_cli_test.sh $<TARGET_FILE:rollsim>
          ${CMAKE_CURRENT_BINARY_DIR}/cli_database)
set_tests_properties(cli.database_files_and_resume PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
# Valgrind cannot run the sanitizers' instrumented binaries.
if(NOT ROLLSIM_SANITIZE)
  add_test(NAME cli.callgrind_per_cell
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/callgrind_per_cell_cli_test.sh $<TARGET_FILE:rollsim>
            ${CMAKE_CURRENT_BINARY_DIR}/cli_callgrind_per_cell)
endif()
include(server/study_tests.cmake)

# The study database: queue, leases, fencing, results (each test on its own SQLite file).
add_executable(rollsim_store_tests server/store_test.cpp server/slurm_jobs_test.cpp
  server/network_filesystem_test.cpp)
target_link_libraries(rollsim_store_tests PRIVATE rollsim_store GTest::gtest_main rollsim_warnings)
# The migrations as files, to make a database of an older schema version.
target_compile_definitions(rollsim_store_tests
  PRIVATE ROLLSIM_MIGRATIONS_DIR="${PROJECT_SOURCE_DIR}/schema/migrations")
gtest_discover_tests(rollsim_store_tests
  TEST_PREFIX "store."
  EXTRA_ARGS --gtest_shuffle
  DISCOVERY_TIMEOUT 60)

# The service end to end: real server, workers and SQLite file on a loopback port, one scenario
# per test (each in its own scratch directory). Debian's python3, which has hypothesis.
function(add_service_scenarios script)
  foreach(scenario IN LISTS ARGN)
    add_test(NAME service.${scenario}
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/server/${script}.py
              $<TARGET_FILE:rollsim-server> $<TARGET_FILE:rollsim-worker> $<TARGET_FILE:rollsim>
              ${CMAKE_CURRENT_BINARY_DIR}/${script} ${scenario})
    set_tests_properties(service.${scenario} PROPERTIES TIMEOUT 600)
  endforeach()
endfunction()
add_service_scenarios(service_e2e_test study_lifecycle worker_killed server_killed remote_worker)
add_service_scenarios(service_robustness_test bad_inputs corrupt_checkpoint concurrency)
add_service_scenarios(service_models_test models database_remote)
add_service_scenarios(service_hostile_test malformed_requests named_files
                      restart_from_stored_run startup_checks slow_clients)
add_service_scenarios(service_fuzz_test fuzz_requests)
add_service_scenarios(service_openapi_test openapi_document live_responses declared_statuses)
add_service_scenarios(service_backup_test backup_while_running)
# declared_statuses checks the statuses that the other service tests met (they record them): a
# fixture, so that it runs after them, and selecting it alone runs them too.
get_directory_property(service_tests TESTS)
list(FILTER service_tests INCLUDE REGEX "^service\\.")
list(REMOVE_ITEM service_tests service.declared_statuses)
set_tests_properties(${service_tests} PROPERTIES FIXTURES_SETUP service_requests)
set_tests_properties(service.declared_statuses PROPERTIES FIXTURES_REQUIRED service_requests)
include(e2e/web_tests.cmake)
add_subdirectory(docs)
add_subdirectory(worker)
add_subdirectory(slurm)
