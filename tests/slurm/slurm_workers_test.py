#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""rollsim workers as Slurm jobs, on a real single-node cluster (scripts/slurm-cluster, in a
scratch directory of its own): scripts/slurm/workers.sbatch as an array of three one-CPU jobs on
two CPUs works a tiny study of three runs through a live server's REST API. One job is sent
SIGTERM mid-run as at its time limit (scancel --signal=TERM --batch: the batch shell only, as
--signal=B:TERM asks): its worker checkpoints, releases the run and the job ends COMPLETED;
the pending job starts in its place, and one of the other two resumes the run, whose history is
still byte-identical to `rollsim run` of its stored case. Every job ends by itself once the queue is empty
(--exit-when-idle). The cluster is taken down whatever happens.

Where no cluster can run (not root, or slurm-wlm and munge not installed: scripts/setup
installs them) it fails saying why, as it does when a cluster does not start.

Usage: slurm_workers_test.py ROLLSIM_SERVER ROLLSIM_WORKER ROLLSIM SCRATCH_DIR [TEST ...]
"""
import os
import re
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "server"))
import service_e2e_test as e2e  # noqa: E402

check = e2e.check
SCRIPTS = os.path.normpath(os.path.join(HERE, "..", "..", "scripts"))
TOKEN = "slurm-test-token"
IDLE_S = 3


class Cluster:
    """scripts/slurm-cluster in `directory`; its commands run with its SLURM_CONF."""

    def __init__(self, directory):
        self.directory = directory
        self.env = dict(os.environ, SLURM_CONF=os.path.join(directory, "slurm.conf"))

    def script(self, command):
        result = subprocess.run([os.path.join(SCRIPTS, "slurm-cluster"), "--dir", self.directory,
                                 command], capture_output=True, text=True, env=self.env,
                                timeout=180)
        check(result.returncode == 0, f"slurm-cluster {command}: {result.returncode}\n"
              f"{result.stdout}{result.stderr}")

    def down(self, home):
        """Stops the cluster, and copies its daemons' logs into `home` beside the others, for
        the tails that a failure prints."""
        self.script("down")
        for log in ["slurmctld.log", "slurmd.log"]:
            path = os.path.join(self.directory, "log", log)
            if os.path.exists(path):
                shutil.copy(path, home)

    def run(self, *command, env=None):
        result = subprocess.run(command, capture_output=True, text=True, timeout=60,
                                env=dict(self.env, **(env or {})))
        check(result.returncode == 0, f"{' '.join(command)}: {result.returncode} {result.stderr}")
        return result.stdout

    def jobs(self, array_id):
        """{job id: (array task id, state, exit code)} of the array's tasks, ended ones too."""
        text = self.run("scontrol", "show", "job", "--oneliner", array_id)
        jobs = {}
        for line in text.splitlines():
            fields = dict(re.findall(r"(\w+)=(\S*)", line))
            jobs[fields["JobId"]] = (fields["ArrayTaskId"], fields["JobState"], fields["ExitCode"])
        return jobs

    def ended_jobs(self, array_id):
        """jobs(array_id) once none of them is pending or running any more, else None."""
        jobs = self.jobs(array_id)
        if any(state in ("PENDING", "RUNNING", "COMPLETING") for _, state, _ in jobs.values()):
            return None
        return jobs


def job_of(attempt):
    """The Slurm job id in a worker name that workers.sbatch gave: NODE/job-ID:PID."""
    match = re.search(r"/job-(\d+):\d+$", attempt["worker"])
    check(match, f"a worker name without its job: {attempt['worker']}")
    return match.group(1)


def wait_for(what, predicate, timeout):
    deadline = time.time() + timeout
    while time.time() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(0.2)
    raise e2e.Failure(f"timed out waiting for {what}")


def test_array_job(home):
    cluster = Cluster(os.path.join(home, "cluster"))
    server = None
    try:
        cluster.script("up")
        server = e2e.Server(home, workers=0, token=TOKEN).start()
        # 300 steps: the workers report once a second, and the preemption must come mid-run.
        study, _, _ = server.submit(e2e.vis4_study("slurm", 150, [2.0, 1.75, 1.5]))
        array_id = cluster.run(
            "sbatch", "--parsable", "--array=1-3", "--cpus-per-task=1",
            f"--output={home}/job-%A_%a.out", os.path.join(SCRIPTS, "slurm", "workers.sbatch"),
            env={"ROLLSIM_SERVER": server.url, "ROLLSIM_TOKEN": TOKEN,
                 "ROLLSIM_WORKER": e2e.WORKER, "ROLLSIM_IDLE": str(IDLE_S)}).strip()
        check(re.fullmatch(r"\d+", array_id), f"sbatch --parsable: {array_id!r}")

        # The first run past its third checkpoint: its job gets SIGTERM, its batch shell only.
        runs = server.get(f"/api/studies/{study['id']}/runs")["items"]
        preempted = e2e.wait_step(server, runs[0]["id"], 35, timeout=60)
        job = job_of(server.get(f"/api/runs/{preempted['id']}")["attempt_log"][-1])
        cluster.run("scancel", "--signal=TERM", "--batch", job)

        done = server.wait_runs(study["id"], lambda rs: all(r["state"] == "succeeded" for r in rs),
                                timeout=120, what="the three runs to succeed")
        ended = wait_for("every job to end", lambda: cluster.ended_jobs(array_id), 60)
        check(len(ended) == 3 and all(s == "COMPLETED" and code == "0:0"
                                      for _, s, code in ended.values()),
              f"the jobs did not all complete with exit 0: {ended}")

        attempts = check_resumed(server, preempted["id"], "preempted")
        check(job_of(attempts[0]) == job and job_of(attempts[1]) != job,
              f"the run was not resumed by another job: {attempts}")
        for r in done:
            for a in server.get(f"/api/runs/{r['id']}")["attempt_log"]:
                check(job_of(a) in ended, f"run {r['id']} ran outside the array: {a}")

        # Each job says why it ended: released at the signal, or idle.
        for job_id, (task, _, _) in ended.items():
            with open(os.path.join(home, f"job-{array_id}_{task}.out")) as f:
                out = f.read()
            why = "released at step" if job_id == job else f"no run to claim for {IDLE_S} s"
            check(why in out, f"job {job_id} (task {task}) does not say '{why}':\n{out[-2000:]}")
    finally:
        if server:
            server.stop()
        cluster.down(home)


def check_resumed(server, run_id, name):
    """A run preempted after its third checkpoint: released without spending an attempt, then
    resumed from step 30 or later and succeeded, its history byte-identical to `rollsim run` of
    its stored case (the reference's scratch directory `name`). Returns its attempts."""
    run = server.get(f"/api/runs/{run_id}")
    attempts = run["attempt_log"]
    check([a["result"] for a in attempts] == ["released", "succeeded"],
          f"the preempted run's attempts: {attempts}")
    check(attempts[1]["resumed_from_step"] >= 30 and run["attempts"] == 0,
          f"resumed from step {attempts[1]['resumed_from_step']}, attempts spent "
          f"{run['attempts']}")
    check(e2e.stored_csv(server, run_id) == e2e.reference_csv(run, name),
          "after the preemption the history is not rollsim run's, byte for byte")
    return attempts


def machine_can_run_a_cluster():
    """Why not, or None."""
    if os.geteuid() != 0:
        return "not root: the cluster's daemons run as root"
    missing = [p for p in ["munged", "slurmctld", "slurmd", "sbatch"] if not shutil.which(p)]
    if missing:
        return f"{', '.join(missing)} missing: scripts/setup installs slurm-wlm and munge"
    return None


if __name__ == "__main__":
    reason = machine_can_run_a_cluster()
    if reason:
        sys.exit(f"FAIL: no cluster can run here: {reason}")
    e2e.run_scenarios({"array_job": test_array_job})
