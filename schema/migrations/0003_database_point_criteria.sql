-- SPDX-License-Identifier: MIT
-- Database points keep all four vortex-breakdown criteria per side (solver/flow/breakdown.hpp),
-- not only the primary one, reversed flow, that breakdown_port_x and breakdown_starboard_x hold.
-- NULL: the criterion is not met over the wing, or the point was stored before this migration.

ALTER TABLE database_points ADD COLUMN breakdown_port_deceleration_x REAL;
ALTER TABLE database_points ADD COLUMN breakdown_port_total_pressure_x REAL;
ALTER TABLE database_points ADD COLUMN breakdown_port_helicity_x REAL;
ALTER TABLE database_points ADD COLUMN breakdown_starboard_deceleration_x REAL;
ALTER TABLE database_points ADD COLUMN breakdown_starboard_total_pressure_x REAL;
ALTER TABLE database_points ADD COLUMN breakdown_starboard_helicity_x REAL;
