#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""rollsim-server --executor slurm on a real single-node cluster (scripts/slurm-cluster): the
server itself submits the worker jobs (scripts/slurm/workers.sbatch, one CPU each on two CPUs)
for a tiny study of three runs. Three jobs are submitted, one per queued run, and no more; the
server is killed with SIGKILL mid-study and restarted on the same database: it finds its three
jobs again (GET /api/executor, squeue) and submits none for the runs they will take. A running
run is then cancelled: the server sends SIGTERM to its job's batch shell, and the job ends. The
other two runs succeed, the one that ran on through the restart with a history byte-identical
to `rollsim run` of its stored case, every run was claimed by one of the three jobs, and every
job ends by itself once the queue is empty. The cluster is taken down whatever happens.

Usage: slurm_executor_test.py ROLLSIM_SERVER ROLLSIM_WORKER ROLLSIM SCRATCH_DIR [TEST ...]
"""
import os
import re
import signal
import socket
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import slurm_workers_test as workers  # noqa: E402

e2e = workers.e2e
check = e2e.check
IDLE_S = 3


class SlurmServer(e2e.Server):
    """rollsim-server --executor slurm on a fixed port, so that the jobs find it again after a
    restart; the jobs' outputs go to its working directory, `home`."""

    def __init__(self, home, port, cluster):
        super().__init__(home, workers=0, token=workers.TOKEN)
        self.port = port
        self.cluster = cluster

    def start(self):
        os.makedirs(self.home, exist_ok=True)
        log_path = os.path.join(self.home, "server.log")
        start = os.path.getsize(log_path) if os.path.exists(log_path) else 0
        log = open(log_path, "a")
        self.process = subprocess.Popen(
            [e2e.SERVER, "--db", os.path.join(self.home, "study.sqlite"),
             "--data", os.path.join(self.home, "data"), "--port", str(self.port),
             "--token", self.token, "--lease", "10", "--executor", "slurm",
             "--slurm-worker", e2e.WORKER, "--slurm-cpus-per-task", "1",
             "--slurm-max-jobs", "3", "--slurm-idle", str(IDLE_S), "--slurm-poll", "0.5",
             "--slurm-cancel-grace", "10"],
            stdout=log, stderr=subprocess.STDOUT, cwd=self.home,
            env=dict(self.cluster.env, OMP_NUM_THREADS="1"))
        self.url = f"http://127.0.0.1:{self.port}"
        workers.wait_for("the server to listen",
                         lambda: "listening on" in self.log()[start:], 30)
        return self

    def log(self):
        with open(os.path.join(self.home, "server.log")) as f:
            return f.read()

    def jobs(self):
        return {j["job_id"]: j for j in self.get("/api/executor")["jobs"]}


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def our_squeue(cluster):
    """{job id: state} of the cluster's rollsim-worker jobs that are still in its queue."""
    out = cluster.run("squeue", "--noheader", "--name=rollsim-worker", "--format=%i %T")
    return dict(line.split() for line in out.splitlines() if line.strip())


def test_executor(home):
    cluster = workers.Cluster(os.path.join(home, "cluster"))
    server = None
    try:
        cluster.script("up")
        server = SlurmServer(home, free_port(), cluster).start()
        executor = server.get("/api/executor")
        check(executor["kind"] == "slurm" and executor["settings"]["max_jobs"] == 3
              and executor["jobs"] == [], f"GET /api/executor at start: {executor}")
        # 500 steps: the restart and the cancellation must come mid-run.
        study, _, _ = server.submit(e2e.vis4_study("executor", 250, [2.0, 1.75, 1.5]))
        runs = server.get(f"/api/studies/{study['id']}/runs")["items"]
        submitted = time.time()
        jobs = workers.wait_for("three jobs", lambda: len(server.jobs()) == 3 and server.jobs(),
                                10)
        running = server.wait_runs(
            study["id"], lambda rs: sum(r["state"] == "running" for r in rs) == 2,
            timeout=30, what="two runs running (two CPUs)")
        print(f"queued run to a running job: {time.time() - submitted:.1f} s")
        running = [r for r in running if r["state"] == "running"]
        e2e.wait_step(server, running[0]["id"], 20, timeout=30)

        # Killed outright while its jobs run, then started again on the same database.
        server.stop(signal.SIGKILL)
        server.start()
        restarted = lambda: server.log().split("listening on")[-1]  # noqa: E731
        workers.wait_for("the restarted server's first round",
                         lambda: "Slurm jobs at start-up" in restarted(), 20)
        check("Slurm jobs at start-up: 3 live, 0 submitted" in restarted(),
              "the restarted server did not carry on with its three jobs alone")
        after = server.jobs()
        check(sorted(after) == sorted(jobs), f"jobs before the restart {sorted(jobs)}, after "
              f"{sorted(after)}")
        check(server.log().count("submitted for the queued runs") == 3,
              "the restarted server submitted jobs for runs that its jobs will take")
        check(len(our_squeue(cluster)) == 3, f"squeue: {our_squeue(cluster)}")

        # A running run cancelled: SIGTERM to its job's batch shell.
        victim = next(r for r in server.get(f"/api/studies/{study['id']}/runs")["items"]
                      if r["state"] == "running")
        job = server.get(f"/api/runs/{victim['id']}")["attempt_log"][-1]["slurm_job_id"]
        check(job in after, f"run {victim['id']}'s attempt names no job of the server: {job}")
        status, _, body = server.post(f"/api/runs/{victim['id']}/cancel")
        check(status == 200, f"cancel: {status} {body[:300]!r}")
        workers.wait_for("SIGTERM to the cancelled run's job",
                         lambda: server.jobs()[job]["term_sent_at"], 10)
        workers.wait_for("the cancelled run's job to end",
                         lambda: not server.jobs()[job]["live"], 30)

        done = server.wait_runs(
            study["id"], lambda rs: all(r["state"] in ("succeeded", "cancelled") for r in rs),
            timeout=60, what="the other two runs to succeed")
        check(sum(r["state"] == "succeeded" for r in done) == 2, f"runs: {done}")
        final = workers.wait_for("every job to end",
                                 lambda: (lambda j: all(not x["live"] for x in j.values()) and j)(
                                     server.jobs()), 30)
        check(len(final) == 3 and all(j["state"] == "COMPLETED" for j in final.values()),
              f"the jobs: {final}")
        check(server.log().count("submitted for the queued runs") == 3, "more jobs submitted")
        claimed = {run for j in final.values() for run in j["runs"]}
        check(claimed == {r["id"] for r in runs}, f"runs claimed by the jobs: {final}")
        for r in done:
            for a in server.get(f"/api/runs/{r['id']}")["attempt_log"]:
                check(a["slurm_job_id"] in final, f"run {r['id']} ran outside the jobs: {a}")
        # The run that went on through the restart, against an uninterrupted `rollsim run`.
        through = server.get("/api/runs/{}".format(next(
            r["id"] for r in done if r["id"] in {x["id"] for x in running}
            and r["state"] == "succeeded")))
        check(e2e.stored_csv(server, through["id"]) == e2e.reference_csv(through, "restart"),
              f"run {through['id']}'s history is not rollsim run's, byte for byte")
        for job_id in final:
            if job_id == job:
                continue
            with open(os.path.join(home, f"rollsim-worker-{job_id}.out")) as f:
                out = f.read()
            check(f"no run to claim for {IDLE_S} s" in out,
                  f"job {job_id} did not end when idle:\n{out[-2000:]}")
    finally:
        if server:
            server.stop()
        cluster.down(home)


if __name__ == "__main__":
    reason = workers.machine_can_run_a_cluster()
    if reason:
        print(f"SKIP: {reason}")
        sys.exit(77)
    e2e.run_scenarios({"executor": test_executor})
