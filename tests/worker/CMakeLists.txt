# SPDX-License-Identifier: MIT
# rollsim-worker --exit-when-idle against a live server, through the REST API and on the file.
foreach(scenario IN ITEMS idle_exit long_run)
  add_test(NAME worker.${scenario}
    COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/worker_idle_test.py
            $<TARGET_FILE:rollsim-server> $<TARGET_FILE:rollsim-worker> $<TARGET_FILE:rollsim>
            ${CMAKE_CURRENT_BINARY_DIR}/worker_idle ${scenario})
  set_tests_properties(worker.${scenario} PROPERTIES TIMEOUT 300)
endforeach()
