# SPDX-License-Identifier: MIT
# Workers as Slurm jobs on a real single-node cluster (scripts/slurm-cluster), from the batch
# template scripts/slurm/workers.sbatch against a live server. In the release build only: what
# it adds to the worker and service tests, which run under the sanitizers too, is the cluster
# and the shell scripts, which they do not instrument. Its two jobs at once take both cores.
# Where no cluster can run (not root, or slurm-wlm and munge not installed) they fail, saying why:
# the executor is part of the product, so CI must not pass without it.
function(add_slurm_test name script scenario timeout)
  add_test(NAME slurm.${name}
    COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/${script}.py
            $<TARGET_FILE:rollsim-server> $<TARGET_FILE:rollsim-worker> $<TARGET_FILE:rollsim>
            ${CMAKE_CURRENT_BINARY_DIR}/${script} ${scenario})
  set_tests_properties(slurm.${name} PROPERTIES
    TIMEOUT ${timeout} PROCESSORS 2 LABELS slurm)
endfunction()
if(NOT ROLLSIM_SANITIZE)
  add_slurm_test(workers_array_job slurm_workers_test array_job 300)
  # The server submits the jobs itself (--executor slurm), is restarted mid-study, cancels a run.
  add_slurm_test(executor slurm_executor_test executor 180)
  # A job preempted and its run resumed by the job submitted for it; a study cancelled, the job
  # of a stopped worker scancelled after the grace period.
  add_slurm_test(executor_preemption slurm_executor_test preemption 180)
endif()
