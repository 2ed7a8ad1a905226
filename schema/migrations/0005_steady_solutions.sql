-- SPDX-License-Identifier: MIT
-- The steady start of each level-3 run as a solution file in the server's data directory
-- (DATA/runs/<run id>/steady.h5), which a later study may start from by the run's id
-- (case.steady.restart_from): the server resolves the id into this file and checks its SHA-256.

CREATE TABLE steady_solutions (
  run_id INTEGER PRIMARY KEY REFERENCES runs(id),
  path TEXT NOT NULL,             -- where the worker wrote it, or the server stored its upload
  sha256 TEXT NOT NULL,
  bytes INTEGER NOT NULL,
  created_at REAL NOT NULL
) STRICT;
