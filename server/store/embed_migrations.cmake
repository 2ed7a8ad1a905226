# SPDX-License-Identifier: MIT
# Writes OUT: one `{version, R"sql(...)sql"},` line per schema/migrations/NNNN_name.sql, in
# order, for server/store/db.cpp. Run as cmake -DDIR=... -DOUT=... -P embed_migrations.cmake.
file(GLOB files "${DIR}/[0-9][0-9][0-9][0-9]_*.sql")
list(SORT files)
set(text "")
foreach(f IN LISTS files)
  get_filename_component(name "${f}" NAME)
  string(SUBSTRING "${name}" 0 4 digits)
  math(EXPR version "${digits}")
  file(READ "${f}" sql)
  string(APPEND text "{${version}, R\"sql(${sql})sql\"},\n")
endforeach()
file(WRITE "${OUT}.tmp" "${text}")
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
