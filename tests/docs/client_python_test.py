#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""`pip install ./clients/python` as the docs tell it, offline, into a fresh virtual environment
of Debian's python3 (the system's setuptools and wheel build it); then, through a live
rollsim-server with a worker and a token, a tiny study driven by the installed client
(client_tiny_study.py) and scripts/watch_study.py, which uses it.

Usage: client_python_test.py ROLLSIM_SERVER ROLLSIM_WORKER SCRATCH_DIR
"""
import os
import shutil
import signal
import subprocess
import sys

from live_server import start_server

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


def main():
    shutil.rmtree(SCRATCH, ignore_errors=True)
    os.makedirs(SCRATCH)
    venv = os.path.join(SCRATCH, "venv")
    install(venv)
    python = os.path.join(venv, "bin", "python")
    server, url = start_server(SERVER, SCRATCH, TOKEN, workers=1, worker=WORKER)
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
