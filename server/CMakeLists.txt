# SPDX-License-Identifier: MIT
# rollsim_study: study documents and their expansion. rollsim_store: the study database
# (SQLite), its queue and results, shared by the server and the local workers. rollsim-server:
# the REST API and the page.
include(study.cmake)

# The migrations travel inside the binaries.
file(GLOB migration_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/schema/migrations/*.sql)
set(migrations_inc ${CMAKE_CURRENT_BINARY_DIR}/generated/migrations.inc)
add_custom_command(
  OUTPUT ${migrations_inc}
  COMMAND ${CMAKE_COMMAND} -DDIR=${PROJECT_SOURCE_DIR}/schema/migrations -DOUT=${migrations_inc}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_migrations.cmake
  DEPENDS ${migration_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_migrations.cmake
  COMMENT "Embedding the SQL migrations")

add_library(rollsim_store
  database_store.cpp
  db.cpp
  events.cpp
  job_queue.cpp
  outcome_rows.cpp
  result_store.cpp
  study_store.cpp
  ${migrations_inc}
)
target_include_directories(rollsim_store PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(rollsim_store PUBLIC rollsim_study rollsim_io SQLite::SQLite3
                      PRIVATE rollsim_warnings)

add_executable(rollsim-server
  main.cpp
  http_guard.cpp
  routes.cpp
  server_options.cpp
  surface_snapshots.cpp
  worker_supervisor.cpp
)
target_link_libraries(rollsim-server PRIVATE rollsim_store PkgConfig::HTTPLIB CLI11::CLI11
                      rollsim_warnings)
target_compile_definitions(rollsim-server PRIVATE ROLLSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           ROLLSIM_VERSION="${PROJECT_VERSION}")
