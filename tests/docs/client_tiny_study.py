# SPDX-License-Identifier: MIT
"""The Python client as a user has it: run by the interpreter of the virtual environment it was
installed into, against a live rollsim-server with a token. Writes the study it submitted to
STUDY_OUT for the next step (scripts/watch_study.py on the same server).

Usage: client_tiny_study.py URL TOKEN VENV STUDY_OUT
"""
import io
import json
import os
import sys
import types

import rollsim_client
from rollsim_client import ApiError, Client
from rollsim_client.progress import Bar

URL, TOKEN, VENV, STUDY_OUT = sys.argv[1:5]


def check(condition, message):
    if not condition:
        sys.exit("FAIL: " + message)


def tiny_study(name, tau_end, points):
    """The tiny grid at 0.5 tau per step, a ramp of the elevons to 5 deg and a hold."""
    return {"name": name,
            "case": {"grid": {"preset": "tiny"}, "steady": {"max_cycles": 40},
                     "time": {"dtau": 0.5, "tau_end": tau_end, "inner_max_cycles": 4},
                     "schedule": {"preset": "custom", "segments": [
                         {"type": "ramp", "tau_start": 0, "tau_end": 3,
                          "delta_start_deg": 0, "delta_end_deg": 5},
                         {"type": "hold", "tau_start": 3, "tau_end": 10000,
                          "delta_start_deg": 5}]}},
            "method": {"type": "list", "variables": [{"path": "numerics.dissipation.vis4"}],
                       "list_of_points": [[p] for p in points]}}


check(os.path.realpath(rollsim_client.__file__).startswith(os.path.realpath(VENV)),
      f"the client comes from {rollsim_client.__file__}, not the virtual environment")
client = Client(URL, TOKEN)

# Submission: idempotent by its key, refusals carry the paths at fault.
study = client.submit(tiny_study("vis4", 5, [2.0, 1.75]), idempotency_key="client-1")
check(study["created"] and study["runs_total"] == 2, f"first submission: {study}")
again = client.submit(tiny_study("vis4", 5, [2.0, 1.75]), idempotency_key="client-1")
check(not again["created"] and again["id"] == study["id"], "a retry is the same study")
try:
    client.submit(tiny_study("bad", 5, [2.0, -1.0]))
    check(False, "a negative vis4 was accepted")
except ApiError as e:
    check(e.status == 422 and "method.list_of_points[1][0]" in e.paths, f"refusal: {e} {e.paths}")
try:
    Client(URL, token="").cancel(study)
    check(False, "a write without the token was accepted")
except ApiError as e:
    check(e.status == 401, f"without the token: {e}")

# Waiting, with every poll seen.
polls = []
runs = client.wait(study, poll=0.2, timeout=120, progress=False, on_update=polls.append)
check(polls and polls[-1] is runs, "on_update sees every poll, the last one returned")
check([r["state"] for r in runs] == ["succeeded", "succeeded"], f"states {runs}")
bar_stream = io.StringIO()
bar = Bar(True, bar_stream)
bar.show(client.study(study), runs)
bar.close()
check("100%" in bar_stream.getvalue() and "2 succeeded" in bar_stream.getvalue(),
      f"progress bar: {bar_stream.getvalue()!r}")

# Histories: rows without pandas, a DataFrame with it, CSV as rollsim run writes it.
rows = client.history(runs[0])
check(isinstance(rows, list) and [r["tau"] for r in rows] == [0.5 * i for i in range(11)],
      f"history rows {rows[:2]}")
sys.modules["pandas"] = types.SimpleNamespace(DataFrame=lambda rows: ("frame", rows))
check(client.history(runs[0]) == ("frame", rows), "a DataFrame when pandas is there")
check(client.history(runs[0], frame=False) == rows, "frame=False keeps the rows")
del sys.modules["pandas"]
csv = client.history_csv(runs[0]).decode().splitlines()
check(csv[0].startswith("tau,phi_deg,") and len(csv) == 12, f"history.csv {csv[:2]}")

# Queries across studies by case value.
low = client.outcomes(kind="end", params={"numerics.dissipation.vis4.lt": 2})
check(len(low) == 1 and low[0]["parameters"] == {"numerics.dissipation.vis4": 1.75},
      f"end outcomes with vis4 < 2: {low}")
check(len(client.outcomes(run=runs[0])) >= 1, "a run's outcomes")
high = client.runs(study=study, params={"numerics.dissipation.vis4.ge": 2})
check([r["id"] for r in high] == [runs[0]["id"]], f"runs with vis4 >= 2: {high}")
check(client.runs(state="succeeded") == runs, "runs across studies by state")

# Cancel and resume a long study.
long = client.submit(tiny_study("long", 2000, [2.0]))
check(client.cancel(long) == 1, "cancel the unfinished run")
check(client.runs(study=long)[0]["state"] == "cancelled", "it is cancelled")
check(client.resume(long) == 1, "resume re-queues it")
check(client.runs(study=long)[0]["state"] in ("queued", "running"), "it is back in the queue")
client.cancel(long)

with open(STUDY_OUT, "w") as f:
    json.dump(tiny_study("watched", 5, [2.0, 1.75]), f)
print("client: all checks passed")
