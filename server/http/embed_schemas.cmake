# SPDX-License-Identifier: MIT
# Writes OUT: one `{"name.schema.json", R"schema(...)schema"},` line per schema/*.schema.json,
# for server/http/openapi_schemas.cpp, so that the OpenAPI document carries the schema files
# themselves. Run as cmake -DDIR=... -DOUT=... -P embed_schemas.cmake.
file(GLOB files "${DIR}/*.schema.json")
list(SORT files)
set(text "")
foreach(f IN LISTS files)
  get_filename_component(name "${f}" NAME)
  file(READ "${f}" schema)
  string(APPEND text "{\"${name}\", R\"schema(${schema})schema\"},\n")
endforeach()
file(WRITE "${OUT}.tmp" "${text}")
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
