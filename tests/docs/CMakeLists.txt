# SPDX-License-Identifier: MIT
# The docs kept true: the case reference is what the schemas give, every relative link resolves,
# the API's curl examples run against a live server, and the Python client installs offline and
# drives a tiny study through one.
add_test(NAME docs.case_reference_current
  COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/case_reference.py --check)
add_test(NAME docs.links_resolve
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/links_test.py ${PROJECT_SOURCE_DIR})
add_test(NAME docs.api_examples_run
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/api_examples_test.py $<TARGET_FILE:rollsim-server>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/api_examples)
set_tests_properties(docs.api_examples_run PROPERTIES TIMEOUT 120)
add_test(NAME client.python_tiny_study
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/client_python_test.py
          $<TARGET_FILE:rollsim-server> $<TARGET_FILE:rollsim-worker>
          ${CMAKE_CURRENT_BINARY_DIR}/client_python)
set_tests_properties(client.python_tiny_study PROPERTIES TIMEOUT 300)
