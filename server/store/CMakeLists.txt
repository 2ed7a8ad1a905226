# SPDX-License-Identifier: MIT
# rollsim_study: study documents checked and expanded into resolved cases. rollsim_store: the
# study database (SQLite): its queue, studies, results, databases and online backup, what the
# server and the local workers share. Headers are included as "store/...".
add_library(rollsim_study study_expander.cpp)
target_include_directories(rollsim_study PUBLIC ${PROJECT_SOURCE_DIR}/server)
target_link_libraries(rollsim_study PUBLIC rollsim_io PRIVATE rollsim_warnings)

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
  backup.cpp
  database_store.cpp
  db.cpp
  events.cpp
  job_queue.cpp
  network_filesystem.cpp
  outcome_rows.cpp
  result_store.cpp
  slurm_jobs.cpp
  steady_solutions.cpp
  study_store.cpp
  ${migrations_inc}
)
target_include_directories(rollsim_store PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(rollsim_store PUBLIC rollsim_study rollsim_io SQLite::SQLite3
                      PRIVATE rollsim_warnings)
