# SPDX-License-Identifier: MIT
# rollsim_worker: the worker's loop over a RunBackend, on the study database (local) or the REST
# API (remote); rollsim-worker: its command line.
add_library(rollsim_worker
  database_job.cpp
  heartbeat.cpp
  job_runner.cpp
  local_backend.cpp
  server_client.cpp
)
target_include_directories(rollsim_worker PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rollsim_worker PUBLIC rollsim_store PRIVATE PkgConfig::HTTPLIB
                      rollsim_warnings)

add_executable(rollsim-worker main.cpp)
target_link_libraries(rollsim-worker PRIVATE rollsim_worker CLI11::CLI11 rollsim_warnings)
