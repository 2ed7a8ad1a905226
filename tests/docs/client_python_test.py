#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""`pip install ./clients/python` as the docs tell it, offline, into a fresh virtual environment
of Debian's python3 (the system's setuptools and wheel build it); then, through a live
rollsim-server with a worker and a token, a tiny study driven by the installed client
(client_tiny_study.py) and scripts/watch_study.py, which uses it.

Usage: client_python_test.py ROLLSIM_SERVER ROLLSIM_WORKER SCRATCH_DIR
"""
import os
import re
import shutil
import signal
import subprocess
import sys
import time

SERVER, WORKER, SCRATCH = sys.argv[1:4]
SOURCE = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
# The interpreter a user on Debian 12 has, whatever python3 runs this script.
DEBIAN_PYTHON = "/usr/bin/python3"
TOKEN = "client-test-token"


def fail(message):
    sys.exit("FAIL: " + message)


def install(venv):
    # A copy: setuptools builds in the source tree (build/, *.egg-info).
    source = os.path.join(SCRATCH, "client-source")
    shutil.copytree(os.path.join(SOURCE, "clients", "python"), source,
                    ignore=shutil.ignore_patterns("build", "*.egg-info", "__pycache__"))
    subprocess.run([DEBIAN_PYTHON, "-m", "venv", "--system-site-packages", venv], check=True)
    subprocess.run([os.path.join(venv, "bin", "pip"), "install", "--quiet", "--no-index",
                    "--no-build-isolation", source], check=True)


def start_server(home):
    log_path = os.path.join(home, "server.log")
    with open(log_path, "w") as log:
        server = subprocess.Popen(
            [SERVER, "--db", os.path.join(home, "study.sqlite"), "--data",
             os.path.join(home, "data"), "--port", "0", "--workers", "1", "--worker-binary",
             WORKER, "--token", TOKEN, "--worker-arg=--poll=0.2", "--worker-arg=--report-every=0.2"],
            stdout=log, stderr=subprocess.STDOUT, env=dict(os.environ, OMP_NUM_THREADS="1"))
    deadline = time.time() + 30
    while time.time() < deadline and server.poll() is None:
        with open(log_path) as log:
            match = re.search(r"listening on (http://[0-9.]+:[0-9]+)/", log.read())
        if match:
            return server, match.group(1)
        time.sleep(0.1)
    server.kill()
    fail("the server did not say where it listens:\n" + open(log_path).read())


def main():
    shutil.rmtree(SCRATCH, ignore_errors=True)
    os.makedirs(SCRATCH)
    venv = os.path.join(SCRATCH, "venv")
    install(venv)
    python = os.path.join(venv, "bin", "python")
    server, url = start_server(SCRATCH)
    try:
        study = os.path.join(SCRATCH, "watched.json")
        subprocess.run([python, os.path.join(SOURCE, "tests", "docs", "client_tiny_study.py"),
                        url, TOKEN, venv, study], check=True)
        out = os.path.join(SCRATCH, "watched")
        watch = subprocess.run([python, os.path.join(SOURCE, "scripts", "watch_study.py"), url,
                                study, out, "--token", TOKEN], capture_output=True, text=True)
        if watch.returncode != 0:
            fail(f"watch_study.py: {watch.returncode}\n{watch.stdout}\n{watch.stderr}")
        if "(queued)" not in watch.stdout or watch.stdout.count("succeeded") < 2:
            fail(f"watch_study.py did not queue and finish the study:\n{watch.stdout}")
        with open(os.path.join(out, "plot_args.txt")) as f:
            listed = [line.split("=")[0] for line in f.read().splitlines()]
        if len(listed) != 2 or not all(
                open(os.path.join(d, "history.csv")).readline().startswith("tau,") for d in listed):
            fail(f"watch_study.py's histories: {listed}")
    finally:
        server.send_signal(signal.SIGTERM)
        server.wait(timeout=60)
    print("client.python_tiny_study: passed")


if __name__ == "__main__":
    main()
