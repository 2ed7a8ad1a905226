-- SPDX-License-Identifier: MIT
-- Aerodynamic databases (testcase.md 8): the steady points of a database run as they are
-- computed, and the databases finished runs built, by id, each with its level-2 table (what a
-- level-2 case's model.table holds), its roll damping and the HDF5 file of the whole.

CREATE TABLE database_points (
  run_id INTEGER NOT NULL REFERENCES runs(id),
  item INTEGER NOT NULL,          -- 1, 2, ... in the order computed
  sweep TEXT NOT NULL CHECK (sweep IN ('up', 'down')),
  delta_deg REAL NOT NULL,
  phi_deg REAL NOT NULL,
  CL_lift REAL NOT NULL,
  CD REAL NOT NULL,
  CY REAL NOT NULL,
  Cl_roll REAL NOT NULL,
  Cm REAL NOT NULL,
  Cn REAL NOT NULL,
  cycles INTEGER NOT NULL,
  residual_drop_orders REAL NOT NULL,
  converged INTEGER NOT NULL CHECK (converged IN (0, 1)),
  breakdown_port_x REAL,          -- NULL: none over the wing
  breakdown_starboard_x REAL,
  PRIMARY KEY (run_id, item)
) STRICT, WITHOUT ROWID;

CREATE TABLE databases (
  id INTEGER PRIMARY KEY,
  run_id INTEGER NOT NULL UNIQUE REFERENCES runs(id),
  alpha_deg REAL NOT NULL,
  mach REAL NOT NULL,
  table_json TEXT NOT NULL,       -- the level-2 table: a case's model.table
  damping_json TEXT NOT NULL,     -- C_lp and the figures of its identification
  path TEXT NOT NULL,             -- the HDF5 file of the whole database
  sha256 TEXT NOT NULL,
  created_at REAL NOT NULL
) STRICT;
