#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# rollsim workers as Slurm jobs: each job (or task of an array job) is one rollsim-worker that
# claims runs from rollsim-server through its REST API, and ends once the queue has been empty
# for a while, so that no allocation is held idle. `rollsim-server --executor slurm` submits it
# one job at a time while runs are queued; by hand, submit it as an array from anywhere the
# server is reachable from the nodes, with sbatch's options on the command line where the ones
# below do not suit (one job without --array):
#
#   ROLLSIM_SERVER=http://login1:8080 ROLLSIM_TOKEN=T ROLLSIM_WORKER=/path/to/rollsim-worker \
#     sbatch --array=1-8 --time=12:00:00 --partition=P scripts/slurm/workers.sbatch
#
# Environment (sbatch passes the submitter's on):
#   ROLLSIM_SERVER   the server's URL, required
#   ROLLSIM_TOKEN    its bearer token; read by the worker from the environment, never put on a
#                    command line that anyone on the node can read with ps
#   ROLLSIM_WORKER   the worker binary on the nodes (default: rollsim-worker on PATH)
#   ROLLSIM_IDLE     seconds without a run to claim before a worker exits (default 300)
#   ROLLSIM_DATA     the worker's data directory (default: one of its own under TMPDIR, the
#                    node's scratch, removed when it ends: its checkpoints are on the server)
#
# Preemption and time limits: Slurm sends SIGTERM (to this script 120 s before the time limit,
# to every process of the job when it is cancelled or preempted); the worker finishes its
# physical step, uploads a checkpoint, releases its run without spending an attempt and exits,
# and another task or the requeued one resumes the run from that checkpoint. A task killed
# outright loses at most one checkpoint interval: its lease runs out and the run is requeued.
#SBATCH --job-name=rollsim-worker
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=2
#SBATCH --signal=B:TERM@120
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=rollsim-worker-%A_%a.out
set -u

: "${ROLLSIM_SERVER:?the server URL: ROLLSIM_SERVER=http://host:port}"
worker="${ROLLSIM_WORKER:-rollsim-worker}"
command -v "$worker" >/dev/null || { echo "workers.sbatch: no $worker on $(hostname)" >&2; exit 2; }
data="${ROLLSIM_DATA:-${TMPDIR:-/tmp}/rollsim-worker-${SLURM_JOB_ID}}"
mkdir -p "$data"
# The allocation's CPUs are the run's OpenMP threads; the runs of a study are the parallelism
# across tasks.
export OMP_NUM_THREADS="${SLURM_CPUS_PER_TASK:-1}"

# The worker runs as a child so that this script can clean up after it; a signal to this
# script (--signal=B:) is passed on.
# Its name in the runs' attempts says which node and job ran them.
"$worker" --server "$ROLLSIM_SERVER" --data "$data" \
  --name "${SLURMD_NODENAME:-$(hostname -s)}/job-${SLURM_JOB_ID}" \
  --exit-when-idle "${ROLLSIM_IDLE:-300}" &
pid=$!
interrupted=0
trap 'interrupted=1; kill -TERM "$pid" 2>/dev/null' TERM INT
status=""
while :; do
  interrupted=0
  code=0
  wait "$pid" || code=$?
  # A trapped signal ends `wait` early; waiting again gives the worker's own status, or 127
  # when a signal came just after it was already reported.
  if [ "$code" -ne 127 ] || [ -z "$status" ]; then status=$code; fi
  [ "$interrupted" -eq 1 ] || break
done
[ -n "${ROLLSIM_DATA:-}" ] || rm -rf "$data"
exit "$status"
