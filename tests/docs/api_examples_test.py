#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The ```sh examples of docs/api.md, in order, in one bash from the source tree against a
fresh rollsim-server with a token and no workers (the runs stay queued, which every example
allows). Every request must succeed but the one refused study, which must be a 422.

Usage: api_examples_test.py ROLLSIM_SERVER SOURCE_DIR SCRATCH_DIR
"""
import os
import re
import shutil
import signal
import subprocess
import sys

from live_server import start_server

SERVER, SOURCE, SCRATCH = sys.argv[1:4]
TOKEN = "api-examples-token"
# Each request's status on stderr, the body still on stdout.
CURL = "curl() { command curl -w '%{stderr}HTTP %{http_code}\\n' \"$@\"; }\n"


def main():
    with open(os.path.join(SOURCE, "docs", "api.md")) as f:
        blocks = re.findall(r"^```sh\n(.*?)^```", f.read(), re.S | re.M)
    if len(blocks) < 5:
        sys.exit(f"FAIL: only {len(blocks)} sh examples in docs/api.md")
    shutil.rmtree(SCRATCH, ignore_errors=True)
    os.makedirs(SCRATCH)
    server, url = start_server(SERVER, SCRATCH, TOKEN)
    try:
        done = subprocess.run(["bash", "-euo", "pipefail", "-c", CURL + "".join(blocks)],
                              cwd=SOURCE, capture_output=True, text=True, timeout=120,
                              env=dict(os.environ, ROLLSIM_URL=url, ROLLSIM_TOKEN=TOKEN))
    finally:
        server.send_signal(signal.SIGTERM)
        server.wait(timeout=60)
    statuses = [int(s) for s in re.findall(r"^HTTP (\d+)$", done.stderr, re.M)]
    requests = sum(len(re.findall(r"^\s*curl ", b, re.M)) for b in blocks)
    refused = [s for s in statuses if not 200 <= s < 300]
    if done.returncode != 0 or len(statuses) != requests or refused != [422]:
        sys.exit(f"FAIL: exit {done.returncode}, {len(statuses)} of {requests} requests, "
                 f"statuses {statuses}\n{done.stdout[-3000:]}\n{done.stderr[-3000:]}")
    print(f"docs.api_examples_run: {requests} requests as documented")


if __name__ == "__main__":
    main()
