-- SPDX-License-Identifier: MIT
-- The Slurm jobs that `rollsim-server --executor slurm` submitted, so that a restarted server
-- finds them again instead of submitting more for the same queued runs. Each job is one
-- rollsim-worker named NODE/job-<job_id> (scripts/slurm/workers.sbatch): the runs a job
-- claimed are the attempts of that worker, so they are not copied here.

CREATE TABLE slurm_jobs (
  job_id INTEGER PRIMARY KEY,     -- Slurm's job id (sbatch --parsable)
  state TEXT NOT NULL,            -- Slurm's JobState when last seen (PENDING, RUNNING, ...)
  active INTEGER NOT NULL CHECK (active IN (0, 1)),  -- pending or running: may claim runs
  submitted_at REAL NOT NULL,
  ended_at REAL,                  -- when the server first saw it ended
  term_sent_at REAL,              -- SIGTERM to its batch shell: a run it held was cancelled
  killed_at REAL,                 -- the plain scancel after the grace period
  updated_at REAL NOT NULL
) STRICT;
CREATE INDEX slurm_jobs_by_active ON slurm_jobs (active, job_id);
