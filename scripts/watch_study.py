#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Submit a study file to a running rollsim-server (or watch one already submitted), show the
progress of its runs in the terminal until they have all ended, then print the outcome table
and save each run's history.csv under OUT/run-<id>/, with OUT/plot_args.txt listing them as
DIR=LABEL for scripts/plot_history.py.

Usage: scripts/watch_study.py URL STUDY.json OUT [--token T]
A repeated call with the same study file is the same submission (Idempotency-Key), so it
watches the runs already there instead of queueing them again.
"""
import argparse
import hashlib
import os
import sys
import time

# The client from this checkout, so that the script runs without installing it.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "clients",
                                "python"))
from rollsim_client import ApiError, Client  # noqa: E402


def label(run):
    return ", ".join(f"{k.split('.')[-1]}={v}" for k, v in run["parameters"].items()) or "base"


def minutes(seconds):
    return "-" if seconds is None else f"{seconds / 60:.1f} min"


def print_runs(runs):
    stamp = time.strftime("%H:%M:%S")
    for r in runs:
        phi = "-" if r["phi_deg"] is None else f"{r['phi_deg']:+7.2f}"
        print(f"{stamp} run {r['id']:3d} {label(r):28s} {r['state']:9s} "
              f"tau {r['tau']:6.1f}/{r['tau_end']:g}  phi {phi} deg  left {minutes(r['eta_s'])}")
    sys.stdout.flush()


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("url")
    parser.add_argument("study")
    parser.add_argument("out")
    parser.add_argument("--token", default=os.environ.get("ROLLSIM_TOKEN", ""))
    args = parser.parse_args()
    client = Client(args.url, args.token or None)
    with open(args.study, "rb") as f:
        key = "file-" + hashlib.sha256(f.read()).hexdigest()[:32]
    try:
        study = client.submit(args.study, idempotency_key=key)
    except ApiError as e:
        sys.exit(f"submission refused ({e.status} {e.title}): {e.detail}\n" +
                 "".join(f"  {p['path']}: {p['detail']}\n" for p in e.errors))
    print(f"study {study['id']} '{study['name']}': {study['runs_total']} runs "
          f"({'queued' if study['created'] else 'submitted before'})")
    print(f"watch it at {args.url}/ (study {study['id']}); Ctrl-C stops watching, not the runs")
    runs = client.wait(study, poll=5, progress=False, on_update=print_runs)

    print("\noutcomes (the end of each run, then its holds):")
    print(f"{'run':>4} {'parameters':28s} {'window tau':>13} {'class':13s} {'branch':16s} "
          f"{'phi_eq':>8}")
    for r in runs:
        for o in sorted(client.outcomes(run=r), key=lambda o: o["kind"] != "end"):
            phi = "-" if o["phi_eq_deg"] is None else f"{o['phi_eq_deg']:+8.2f}"
            print(f"{r['id']:4d} {label(r) if o['kind'] == 'end' else '  ' + o['kind']:28s} "
                  f"{o['tau_start']:6.1f}-{o['tau_end']:<6.1f} {o['classification']:13s} "
                  f"{o['branch']:16s} {phi}")
        directory = os.path.join(args.out, f"run-{r['id']}")
        os.makedirs(directory, exist_ok=True)
        with open(os.path.join(directory, "history.csv"), "wb") as f:
            f.write(client.history_csv(r))
    with open(os.path.join(args.out, "plot_args.txt"), "w") as f:
        for r in runs:
            f.write(f"{os.path.join(args.out, 'run-' + str(r['id']))}=run {r['id']}: {label(r)}\n")
    failed = [r for r in runs if r["state"] != "succeeded"]
    for r in failed:
        print(f"run {r['id']} ended {r['state']}: {r['error']}")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
