#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Quasi-static roll continuation: steady solutions at fixed elevon deflection along phi, the up
sweep from phi_min to phi_max, then the down sweep back, each point restarted from its
neighbour's solution so that a sweep stays on the branch of vortex breakdown it is on.

A point restarted from its neighbour first runs --min-cycles cycles whatever its residual (in
DIR/settle): the neighbour's solution differs from the new attitude's mostly in the far field, so
its density residual can meet a drop measured from the free stream's (steady.drop_from
free-stream) at the first cycle, before the new free stream has entered the domain. The point
then restarts from there with the case's own stopping rule; its cycles are the sum.

Every point is one `rollsim steady` run in its own directory (solution.h5, result.json,
convergence.csv, the volume and surface files), so that later analyses (new breakdown criteria,
ParaView) read the solutions without solving again. A finished point is never solved twice:
running the same command again (after an interruption) continues with the first point that has
no result.json. points.csv collects every point in the columns of `rollsim database`'s points.csv
plus the four breakdown criteria per side, so scripts/plot_database.py plots it as it plots a
database.

With --unsteady-tau T, a point that reaches no steady state (stopped at its cycle limit) is then
converged in time at its fixed phi (scripts/fixed_phi.py, in DIR/fixed, from its stalled
solution, T convective times): points.csv gives the mean and the range of C_l and of the
breakdown positions over the last three quarters of that run beside the stalled values. The
sweep goes on from the stalled solution either way, so that the branch followed does not depend
on the option.

    scripts/continuation.py --out runs/paper-jst --case studies/cases/paper-lu-sgs.json \
        --phi-min -36 --phi-max 36 --step 2
"""

import argparse
import csv
import json
import os
import subprocess
import sys
import time

import fixed_phi

CRITERIA = ("reversed_flow_x", "deceleration_x", "total_pressure_x", "helicity_x")


def phis(lo, hi, step):
    n = round((hi - lo) / step)
    if n < 1 or abs(lo + n * step - hi) > 1e-9:
        sys.exit(f"--phi-max - --phi-min must be a positive multiple of --step ({lo}, {hi}, {step})")
    return [lo + i * step for i in range(n + 1)]


def point_dir(out, sweep, phi):
    return os.path.join(out, f"{sweep}_{phi:+.2f}")


def number(x):
    return "" if x is None else repr(x)


def criteria_of(result, side):
    b = result.get("breakdown", {}).get(side)
    if b is None:  # a result written before the several criteria: only the primary one
        legacy = result.get(f"breakdown_{side}_x")
        return [legacy, None, None, None]
    return [b.get(c) for c in CRITERIA]


TIME_QUANTITIES = ("Cl", "breakdown_port_x", "breakdown_starboard_x")


def time_columns(summary):
    """The dual-time statistics of a point, empty where it was not flown in time."""
    if summary is None:
        return [""] * (1 + 3 * len(TIME_QUANTITIES))
    return [repr(summary["to_tau"])] + [number(summary[q][stat]) for q in TIME_QUANTITIES
                                        for stat in ("mean", "min", "max")]


def write_points(out, done):
    header = ["sweep", "delta_deg", "phi_deg", "CL", "CD", "CY", "Cl", "Cm", "Cn", "cycles",
              "residual_drop_orders", "converged", "breakdown_port_x", "breakdown_starboard_x"]
    header += [f"port_{c}" for c in CRITERIA] + [f"starboard_{c}" for c in CRITERIA]
    header += ["wall_s", "time_tau"] + [f"{q}_time_{stat}" for q in TIME_QUANTITIES
                                        for stat in ("mean", "min", "max")]
    tmp = os.path.join(out, "points.csv.tmp")
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for sweep, r in done:
            port = criteria_of(r, "port")
            starboard = criteria_of(r, "starboard")
            w.writerow([sweep, r["delta_deg"], r["phi_deg"], r["CL"], r["CD"], r["CY"], r["Cl"],
                        r["Cm"], r["Cn"], r["cycles"], r["residual_drop_orders"],
                        1 if r["converged"] else 0, number(port[0]), number(starboard[0])]
                       + [number(x) for x in port + starboard] + [r.get("wall_s", "")]
                       + time_columns(r.get("time")))
    os.replace(tmp, os.path.join(out, "points.csv"))


def steady(a, phi, out, start, extra):
    """One `rollsim steady` run into out/ (its output in out/log.txt); its result line."""
    cmd = [a.rollsim, "steady", a.case, "--phi", str(phi), "--delta", str(a.delta), "--out", out]
    for s in a.set + extra:
        cmd += ["--set", s]
    if start:
        cmd += ["--set", f"steady.restart={start}"]
    os.makedirs(out, exist_ok=True)
    log_file = os.path.join(out, "log.txt")
    with open(log_file, "w") as log:
        code = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT).returncode
    if code != 0:
        sys.exit(f"phi {phi}: rollsim steady failed ({code}), see {log_file}")
    with open(log_file) as log:
        return json.loads(log.read().strip().splitlines()[-1])


def time_note(result):
    t = result.get("time")
    if t is None:
        return ""
    cl = t["Cl"]
    return f"  in time to tau {t['to_tau']:g}: Cl {cl['mean']:+.4e} ({cl['min']:+.4e} to {cl['max']:+.4e})"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", required=True, help="directory of the points")
    ap.add_argument("--case", required=True, help="case file of the steady solutions")
    ap.add_argument("--rollsim", default="build/bin/rollsim")
    ap.add_argument("--phi-min", type=float, default=-36.0)
    ap.add_argument("--phi-max", type=float, default=36.0)
    ap.add_argument("--step", type=float, default=2.0)
    ap.add_argument("--delta", type=float, default=0.0)
    ap.add_argument("--start", default="", help="solution.h5 the first point restarts from "
                    "(default: the free stream)")
    ap.add_argument("--set", action="append", default=[], help="case override path=value")
    ap.add_argument("--down-to", type=float, help="where the down sweep ends (default: --phi-min; "
                    "at delta 0 the loop is mirror symmetric, so a half loop from 0 to phi_max and "
                    "back below 0 shows both branches)")
    ap.add_argument("--no-down", action="store_true", help="the up sweep only")
    ap.add_argument("--min-cycles", type=int, default=20,
                    help="cycles a restarted point runs before its residual may stop it")
    ap.add_argument("--unsteady-tau", type=float, default=0.0,
                    help="convective times of dual time at fixed phi for a point that reaches "
                    "no steady state (0: none)")
    a = ap.parse_args()

    up = phis(a.phi_min, a.phi_max, a.step)
    plan = [("up", p) for p in up]
    if not a.no_down:
        down_to = a.phi_min if a.down_to is None else a.down_to
        plan += [("down", p) for p in reversed(phis(down_to, a.phi_max, a.step)[:-1])]
    os.makedirs(a.out, exist_ok=True)
    done = []
    previous = a.start
    t0 = time.monotonic()
    for n, (sweep, phi) in enumerate(plan, 1):
        d = point_dir(a.out, sweep, phi)
        result_file = os.path.join(d, "result.json")
        if not os.path.exists(result_file):
            os.makedirs(d, exist_ok=True)
            settle_cycles = 0
            settle_s = 0.0
            start = previous
            if previous and a.min_cycles > 0:
                settle = steady(a, phi, os.path.join(d, "settle"), previous,
                                ["steady.residual_drop=16", f"steady.max_cycles={a.min_cycles}"])
                settle_cycles = settle["cycles"]
                settle_s = settle["wall_s"]
                start = os.path.join(d, "settle", "solution.h5")
            result = steady(a, phi, d, start, [])
            result["cycles"] += settle_cycles
            result["settle_cycles"] = settle_cycles
            result["wall_s"] += settle_s
            if a.unsteady_tau > 0 and not result["converged"]:
                fixed = os.path.join(d, "fixed")
                fixed_phi.run(a.rollsim, a.case, phi, a.delta, os.path.join(d, "solution.h5"),
                              fixed, a.unsteady_tau, a.set)
                result["time"] = fixed_phi.summary(os.path.join(fixed, "history.csv"),
                                                   a.unsteady_tau / 4)
            tmp = result_file + ".tmp"
            with open(tmp, "w") as f:
                json.dump(result, f)
            os.replace(tmp, result_file)
        with open(result_file) as f:
            result = json.load(f)
        done.append((sweep, result))
        previous = os.path.join(d, "solution.h5")
        write_points(a.out, done)
        port, starboard = criteria_of(result, "port")[0], criteria_of(result, "starboard")[0]
        print(f"point {n:3d}/{len(plan)}  {sweep:4s}  phi {phi:+7.2f}  Cl {result['Cl']:+.4e}  "
              f"cycles {result['cycles']:4d}  drop {result['residual_drop_orders']:.2f}"
              f"{'' if result['converged'] else ' (not converged)'}  breakdown port "
              f"{'-' if port is None else f'{port:.3f}'} starboard "
              f"{'-' if starboard is None else f'{starboard:.3f}'}{time_note(result)}  "
              f"{time.monotonic() - t0:.0f} s", flush=True)


if __name__ == "__main__":
    main()
