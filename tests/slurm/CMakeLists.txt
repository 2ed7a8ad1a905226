# SPDX-License-Identifier: MIT
# Workers as Slurm jobs on a real single-node cluster (scripts/slurm-cluster), from the batch
# template scripts/slurm/workers.sbatch against a live server. In the release build only: what
# it adds to the worker and service tests, which run under the sanitizers too, is the cluster
# and the shell scripts, which they do not instrument. Its two jobs at once take both cores.
if(NOT ROLLSIM_SANITIZE)
  add_test(NAME slurm.workers_array_job
    COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/slurm_workers_test.py
            $<TARGET_FILE:rollsim-server> $<TARGET_FILE:rollsim-worker> $<TARGET_FILE:rollsim>
            ${CMAKE_CURRENT_BINARY_DIR}/slurm_workers array_job)
  # 77: no cluster can run on this machine (not root, or slurm-wlm and munge not installed).
  set_tests_properties(slurm.workers_array_job PROPERTIES
    TIMEOUT 300 SKIP_RETURN_CODE 77 PROCESSORS 2 LABELS slurm)
  # The server submits the jobs itself (--executor slurm), is restarted mid-study, cancels a run.
  add_test(NAME slurm.executor
    COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/slurm_executor_test.py
            $<TARGET_FILE:rollsim-server> $<TARGET_FILE:rollsim-worker> $<TARGET_FILE:rollsim>
            ${CMAKE_CURRENT_BINARY_DIR}/slurm_executor executor)
  set_tests_properties(slurm.executor PROPERTIES
    TIMEOUT 180 SKIP_RETURN_CODE 77 PROCESSORS 2 LABELS slurm)
endif()
