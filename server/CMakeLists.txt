# SPDX-License-Identifier: MIT
# store/: the study database that the server and the local workers share (rollsim_store). http/:
# rollsim-server, the REST API and the page on top of it.
add_subdirectory(store)
add_subdirectory(http)
