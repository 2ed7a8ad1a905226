# SPDX-License-Identifier: MIT
# rollsim-server: the REST API (the routes by resource in routes/, in one table), the page, the
# supervisor of local workers, the Slurm executor, on the store. Headers are included as
# "http/...".

# The study and case schemas travel inside the binary, for the OpenAPI document.
file(GLOB schema_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/schema/*.schema.json)
set(schemas_inc ${CMAKE_CURRENT_BINARY_DIR}/generated/schemas.inc)
add_custom_command(
  OUTPUT ${schemas_inc}
  COMMAND ${CMAKE_COMMAND} -DDIR=${PROJECT_SOURCE_DIR}/schema -DOUT=${schemas_inc}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_schemas.cmake
  DEPENDS ${schema_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_schemas.cmake
  COMMENT "Embedding the JSON schemas")

add_executable(rollsim-server
  main.cpp
  auth.cpp
  bounded_server.cpp
  http_guard.cpp
  http_service.cpp
  json_body.cpp
  openapi_schemas.cpp
  pagination.cpp
  problem_details.cpp
  request_params.cpp
  route_table.cpp
  routes/admin.cpp
  routes/databases.cpp
  routes/executor.cpp
  routes/events.cpp
  routes/outcomes.cpp
  routes/page.cpp
  routes/runs.cpp
  routes/studies.cpp
  routes/worker.cpp
  server_files.cpp
  server_options.cpp
  slurm_executor.cpp
  surface_snapshots.cpp
  worker_supervisor.cpp
  ${schemas_inc}
)
target_include_directories(rollsim-server PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(rollsim-server PRIVATE rollsim_store PkgConfig::HTTPLIB CLI11::CLI11
                      rollsim_warnings)
target_compile_definitions(rollsim-server PRIVATE ROLLSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           ROLLSIM_VERSION="${PROJECT_VERSION}")
