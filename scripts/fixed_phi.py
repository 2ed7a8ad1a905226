#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""A roll angle where the steady iteration reaches no steady state, converged in time instead:
a dual-time `rollsim run` at fixed phi and delta (motion.coupling fixed, no elevon schedule) from
a solution file, for --tau convective times, then the mean and the range of C_l, C_L, C_D and of
the breakdown positions (primary criterion, reversed axial flow) over the steps after --from-tau.

A flow that settles gives a range near zero and a steady value that the stalled steady iteration
could not give; a flow that keeps moving (an unsteady burst) gives its time mean and the band it
moves in. The run is resumable: the same command again continues from its newest checkpoint.

Each physical step ends on the case's inner residual drop or cycle limit only
(time.inner_cl_change 0 unless --set says otherwise): the C_l-change rule serves the coupled
runs, and at a symmetric attitude, where C_l is zero by symmetry however the flow moves, it would
end every step after two cycles.

    scripts/fixed_phi.py --case studies/cases/paper.json --phi 10 --start DIR/solution.h5 \\
        --out DIR/fixed --tau 20 [--from-tau 5] [--set path=value ...]

Prints the summary as one JSON line and writes it to OUT/summary.json.
"""

import argparse
import csv
import json
import math
import os
import subprocess
import sys

QUANTITIES = ("Cl", "CL", "CD", "breakdown_port_x", "breakdown_starboard_x")


def run(rollsim, case, phi, delta, start, out, tau, overrides):
    """The dual-time run into out/ (its log in out/../NAME.log); resumes if it has checkpoints."""
    cmd = [rollsim, "run", case, "--dir", out]
    if os.path.isdir(os.path.join(out, "checkpoints")):
        cmd.append("--resume")
    schedule = ["schedule.preset=none"]
    if delta != 0.0:
        hold = {"type": "hold", "tau_start": 0.0, "tau_end": tau, "delta_start_deg": delta}
        schedule = ["schedule.preset=custom", f"schedule.segments={json.dumps([hold])}"]
    for s in ["motion.coupling=fixed", f"motion.phi0_deg={phi}", "steady.max_cycles=1",
              f"steady.restart={start}", f"time.tau_end={tau}", "time.inner_cl_change=0",
              "output.snapshot_tau=[]"] + schedule + overrides:
        cmd += ["--set", s]
    log_file = os.path.normpath(out) + ".log"
    with open(log_file, "a") as log:
        code = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT).returncode
    if code != 0:
        sys.exit(f"phi {phi}: rollsim run failed ({code}), see {log_file}")


def summary(history_csv, from_tau):
    """Mean, least and largest of each quantity over the steps with tau >= from_tau; for the
    breakdown positions also the share of those steps with a breakdown over the wing (the
    statistics are over those steps only)."""
    with open(history_csv) as f:
        rows = [r for r in csv.DictReader(f) if float(r["tau"]) >= from_tau]
    if not rows:
        sys.exit(f"{history_csv}: no step at tau >= {from_tau}")
    out = {"from_tau": from_tau, "to_tau": float(rows[-1]["tau"]), "steps": len(rows),
           "inner_cycles_mean": sum(int(r["inner_cycles"]) for r in rows) / len(rows)}
    for q in QUANTITIES:
        values = [float(r[q]) for r in rows if r[q] != ""]
        stats = {"mean": None, "min": None, "max": None}
        if values:
            stats = {"mean": math.fsum(values) / len(values), "min": min(values),
                     "max": max(values)}
        if q.startswith("breakdown"):
            stats["share"] = len(values) / len(rows)
        out[q] = stats
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--case", required=True)
    ap.add_argument("--phi", type=float, required=True)
    ap.add_argument("--delta", type=float, default=0.0)
    ap.add_argument("--start", required=True, help="solution.h5 to start from")
    ap.add_argument("--out", required=True, help="the run's directory")
    ap.add_argument("--tau", type=float, default=20.0, help="convective times to run")
    ap.add_argument("--from-tau", type=float, help="where the statistics start (default tau / 4)")
    ap.add_argument("--rollsim", default="build/bin/rollsim")
    ap.add_argument("--set", action="append", default=[], help="case override path=value")
    a = ap.parse_args()
    run(a.rollsim, a.case, a.phi, a.delta, a.start, a.out, a.tau, a.set)
    result = summary(os.path.join(a.out, "history.csv"),
                     a.tau / 4 if a.from_tau is None else a.from_tau)
    result.update({"phi_deg": a.phi, "delta_deg": a.delta, "tau_end": a.tau})
    with open(os.path.join(a.out, "summary.json"), "w") as f:
        json.dump(result, f, indent=1)
    print(json.dumps(result))


if __name__ == "__main__":
    main()
