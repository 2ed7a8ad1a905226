#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""rollsim-worker --exit-when-idle S against a live server, through its REST API (--server) and
on its SQLite file (--db): on an empty queue the worker exits 0 after S seconds, saying why;
a run that is queued is claimed and one that takes longer than S runs to its end, the idle time
counting from there. Same harness and arguments as tests/server/service_e2e_test.py.

Usage: worker_idle_test.py ROLLSIM_SERVER ROLLSIM_WORKER ROLLSIM SCRATCH_DIR [TEST ...]
"""
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "server"))
import service_e2e_test as e2e  # noqa: E402

check = e2e.check
TOKEN = "idle-test-token"
IDLE_S = 2.0
# Beyond S, for the worker's start, its last claim and the exit (a sanitizer build is slower).
MARGIN_S = 5.0


def start_worker(home, name, service, idle=None):
    """rollsim-worker `name` on `service` (its --server or --db arguments); (process, start)."""
    command = [e2e.WORKER, *service, "--data", os.path.join(home, name), "--name", name,
               "--heartbeat=0.5", "--poll=0.2", "--report-every=0.2"]
    command += ["--exit-when-idle"] + ([] if idle is None else [str(idle)])
    env = {k: v for k, v in os.environ.items() if k != "ROLLSIM_TOKEN"}
    env["OMP_NUM_THREADS"] = "1"
    log = open(os.path.join(home, f"{name}.log"), "w")
    return subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, env=env), time.time()


def services(server, home):
    return {"remote": ["--server", server.url, "--token", TOKEN],
            "db": ["--db", os.path.join(home, "study.sqlite")]}


def wait_exit(name, process, timeout):
    """The exit code and the time of the exit."""
    try:
        code = process.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        raise e2e.Failure(f"{name}: still running after {timeout} s")
    return code, time.time()


def log_of(home, name):
    with open(os.path.join(home, f"{name}.log")) as f:
        return f.read()


def test_idle(home):
    server = e2e.Server(home, workers=0, token=TOKEN).start()
    try:
        started = {name: start_worker(home, name, args, IDLE_S)
                   for name, args in services(server, home).items()}
        for name, (process, start) in started.items():
            code, end = wait_exit(name, process, IDLE_S + 60)
            check(code == 0, f"{name}: the idle worker exited {code}")
            check(IDLE_S <= end - start <= IDLE_S + MARGIN_S,
                  f"{name}: exited {end - start:.1f} s after its start, not about {IDLE_S} s")
            check(f"no run to claim for {IDLE_S:g} s" in log_of(home, name),
                  f"{name}: the worker does not say why it exits")

        # Alone the flag means at once (at the first empty claim); a negative time is refused.
        process, start = start_worker(home, "at-once", services(server, home)["remote"])
        code, end = wait_exit("at-once", process, 60)
        check(code == 0 and end - start <= MARGIN_S, f"--exit-when-idle alone: {code} after "
              f"{end - start:.1f} s")
        process, _ = start_worker(home, "negative", services(server, home)["db"], -1)
        check(wait_exit("negative", process, 60)[0] != 0, "--exit-when-idle -1 was accepted")
    finally:
        server.stop()


def test_busy(home):
    """Two workers, one per service, and a study of two runs longer than S each: each worker
    claims a run while idle for less than S, runs it to its end and exits S after that."""
    server = e2e.Server(home, workers=0, token=TOKEN).start()
    workers = {}
    try:
        workers = {name: start_worker(home, name, args, IDLE_S)
                   for name, args in services(server, home).items()}
        # 480 steps: seconds, at least twice S on a fast machine.
        study, _, _ = server.submit(e2e.vis4_study("busy", 240, [2.0, 1.75]))
        exits = {name: wait_exit(name, process, 300) for name, (process, _) in workers.items()}
        runs = server.wait_runs(study["id"], lambda rs: all(r["state"] == "succeeded" for r in rs),
                                timeout=10, what="both runs to succeed before the workers exit")
        attempts = [a for r in runs for a in server.get(f"/api/runs/{r['id']}")["attempt_log"]]
        check(len(attempts) == 2 and all(a["result"] == "succeeded" for a in attempts),
              f"one successful attempt per run: {attempts}")
        for name, (code, end) in exits.items():
            check(code == 0, f"{name}: exited {code}")
            mine = [a for a in attempts if a["worker"].startswith(name + ":")]
            check(mine, f"{name} ran no run: {attempts}")
            for a in mine:
                check(a["ended_at"] - a["started_at"] > IDLE_S,
                      f"{name}: its run took {a['ended_at'] - a['started_at']:.1f} s, not more "
                      f"than S = {IDLE_S} s")
            last = max(a["ended_at"] for a in mine)
            check(IDLE_S - 0.5 <= end - last <= IDLE_S + MARGIN_S,
                  f"{name}: exited {end - last:.1f} s after its last run ended, not about "
                  f"{IDLE_S} s")
    finally:
        for process, _ in workers.values():
            if process.poll() is None:
                process.kill()
                process.wait()
        server.stop()


if __name__ == "__main__":
    e2e.run_scenarios({"idle_exit": test_idle, "long_run": test_busy})
