# SPDX-License-Identifier: MIT
"""A rollsim-server on a free loopback port for the docs' tests, its log in its home."""
import os
import re
import subprocess
import time


def start_server(server, home, token, workers=0, worker=None):
    """The running process and its URL, once it says where it listens."""
    log_path = os.path.join(home, "server.log")
    command = [server, "--db", os.path.join(home, "study.sqlite"), "--data",
               os.path.join(home, "data"), "--port", "0", "--workers", str(workers),
               "--token", token]
    if worker:
        command += ["--worker-binary", worker, "--worker-arg=--poll=0.2",
                    "--worker-arg=--report-every=0.2"]
    with open(log_path, "w") as log:
        process = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT,
                                   env=dict(os.environ, OMP_NUM_THREADS="1"))
    deadline = time.time() + 30
    while time.time() < deadline and process.poll() is None:
        with open(log_path) as log:
            match = re.search(r"listening on (http://[0-9.]+:[0-9]+)/", log.read())
        if match:
            return process, match.group(1)
        time.sleep(0.1)
    process.kill()
    with open(log_path) as log:
        raise RuntimeError("the server did not say where it listens:\n" + log.read())
