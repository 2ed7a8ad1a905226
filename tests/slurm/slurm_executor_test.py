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
job ends by itself once the queue is empty (scenario executor).

Scenario preemption: a job running a run of a study of two is sent SIGTERM mid-run as at a
preemption (scancel --signal=TERM --batch); its worker checkpoints and releases the run without
spending an attempt, the job ends COMPLETED, and the job that the executor submits for the run
resumes it, its history byte-identical to `rollsim run`. Then a study of four runs is cancelled
while two run, one of them on a worker stopped with SIGSTOP: both jobs get SIGTERM, the other
ends by itself, the stopped one gets the plain scancel after --slurm-cancel-grace and ends
CANCELLED; the queued runs are cancelled and no job is submitted for them.

The cluster is taken down whatever happens.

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

    def __init__(self, home, port, cluster, max_jobs=3, cancel_grace=10):
        super().__init__(home, workers=0, token=workers.TOKEN)
        self.port = port
        self.cluster = cluster
        self.max_jobs = max_jobs
        self.cancel_grace = cancel_grace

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
             "--slurm-max-jobs", str(self.max_jobs), "--slurm-idle", str(IDLE_S),
             "--slurm-poll", "0.5", "--slurm-cancel-grace", str(self.cancel_grace)],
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


def submissions(server):
    return server.log().count("submitted for the queued runs")


def all_ended(server):
    """The server's jobs once none is live any more, else None."""
    jobs = server.jobs()
    return jobs if jobs and all(not j["live"] for j in jobs.values()) else None


def worker_pid(attempt):
    """The pid in a worker name that workers.sbatch gave: NODE/job-ID:PID."""
    return int(re.search(r":(\d+)$", attempt["worker"]).group(1))


def process_state(pid):
    """The state letter of /proc/PID/stat (T: stopped)."""
    with open(f"/proc/{pid}/stat") as f:
        return f.read().rsplit(")", 1)[1].split()[0]


def test_preemption(home):
    cluster = workers.Cluster(os.path.join(home, "cluster"))
    server = None
    try:
        cluster.script("up")
        # A short grace, so that the plain scancel of a job that does not end comes soon.
        server = SlurmServer(home, free_port(), cluster, max_jobs=3, cancel_grace=5).start()

        # A job preempted mid-run: its run goes back to the queue and a job that the executor
        # submits for it resumes it (a requeued job would wait for its credential to expire).
        study, _, _ = server.submit(e2e.vis4_study("preempted", 250, [2.0, 1.75]))
        runs = server.get(f"/api/studies/{study['id']}/runs")["items"]
        first = workers.wait_for("two jobs", lambda: len(server.jobs()) == 2 and server.jobs(),
                                 10)
        preempted = e2e.wait_step(server, runs[0]["id"], 35, timeout=60)
        job = server.get(f"/api/runs/{preempted['id']}")["attempt_log"][-1]["slurm_job_id"]
        check(job in first, f"run {preempted['id']}'s attempt names no job of the server: {job}")
        cluster.run("scancel", "--signal=TERM", "--batch", str(job))
        workers.wait_for("the preempted job to end", lambda: not server.jobs()[job]["live"], 30)
        check(server.jobs()[job]["state"] == "COMPLETED", f"the preempted job: {server.jobs()}")
        server.wait_runs(study["id"], lambda rs: all(r["state"] == "succeeded" for r in rs),
                         timeout=90, what="the two runs to succeed")
        jobs = workers.wait_for("every job to end", lambda: all_ended(server), 30)
        resumer = set(jobs) - set(first)
        check(len(jobs) == 3 and submissions(server) == 3,
              f"not one job more for the preempted run: {jobs}")
        attempts = workers.check_resumed(server, preempted["id"], "executor-preempted")
        check([a["slurm_job_id"] for a in attempts] == [job] + sorted(resumer),
              f"the preempted run was not resumed by the job submitted for it: {attempts}")
        with open(os.path.join(home, f"rollsim-worker-{job}.out")) as f:
            out = f.read()
        check("released at step" in out, f"job {job} did not release its run:\n{out[-2000:]}")

        # The whole study cancelled with two runs running, one of them on a worker that is
        # stopped (SIGSTOP) and so cannot end at the SIGTERM: its job gets the plain scancel
        # after the grace period. The queued runs are cancelled and get no jobs.
        study, _, _ = server.submit(e2e.vis4_study("cancelled", 250, [2.0, 1.75, 1.5, 1.25]))
        wanted = lambda: (lambda j: len(j) == 6 and j)(server.jobs())  # noqa: E731
        study_jobs = {k: v for k, v in workers.wait_for("three jobs more", wanted, 10).items()
                          if k not in jobs}
        running = server.wait_runs(
            study["id"], lambda rs: sum(r["state"] == "running" and r["step"] >= 10
                                        for r in rs) == 2,
            timeout=60, what="two runs running (two CPUs)")
        held = {}
        for r in running:
            if r["state"] == "running":
                attempt = server.get(f"/api/runs/{r['id']}")["attempt_log"][-1]
                held[attempt["slurm_job_id"]] = worker_pid(attempt)
        check(len(held) == 2 and set(held) <= set(study_jobs), f"the running jobs: {held}")
        stopped, going = sorted(held)
        os.kill(held[stopped], signal.SIGSTOP)
        workers.wait_for("the worker to stop", lambda: process_state(held[stopped]) == "T", 5)
        status, _, body = server.post(f"/api/studies/{study['id']}/cancel")
        check(status == 200, f"cancel the study: {status} {body[:300]!r}")
        after = server.get(f"/api/studies/{study['id']}/runs")["items"]
        check(all(r["state"] == "cancelled" for r in after), f"runs after the cancel: {after}")
        workers.wait_for("SIGTERM to both running jobs",
                         lambda: all(server.jobs()[j]["term_sent_at"] for j in held), 10)
        workers.wait_for("the scancel of the stopped worker's job",
                         lambda: server.jobs()[stopped]["killed_at"], 30)
        ended = workers.wait_for("every job to end", lambda: all_ended(server), 60)
        # A few rounds more: nothing is submitted for the cancelled runs.
        time.sleep(2)
        check(len(server.jobs()) == 6 and submissions(server) == 6,
              f"jobs submitted after the study was cancelled: {server.jobs()}")
        term = ended[stopped]["term_sent_at"]
        check(ended[stopped]["killed_at"] >= term + 5 and ended[stopped]["state"] == "CANCELLED",
              f"the stopped worker's job: {ended[stopped]}")
        check("Slurm job %d still live after the grace period: scancel\n" % stopped
              in server.log(), "the server did not say it scancelled the job")
        check(ended[going]["killed_at"] is None and ended[going]["state"] == "COMPLETED",
              f"the job that ended at its SIGTERM: {ended[going]}")
        for job_id in set(study_jobs) - set(held):
            check(ended[job_id]["term_sent_at"] is None and ended[job_id]["runs"] == []
                  and ended[job_id]["state"] == "COMPLETED",
                  f"the job that was pending at the cancel: {ended[job_id]}")
    finally:
        if server:
            server.stop()
        cluster.down(home)


if __name__ == "__main__":
    reason = workers.machine_can_run_a_cluster()
    if reason:
        sys.exit(f"FAIL: no cluster can run here: {reason}")
    e2e.run_scenarios({"executor": test_executor, "preemption": test_preemption})
