#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The roll history of one or more coupled runs (`rollsim run --dir DIR`), overlaid: phi(tau),
C_l(tau) and the elevon schedule delta(tau), with the inner cycles each step used.

Usage: scripts/plot_history.py OUT.png DIR[=LABEL][@TAU0] [...] [--tau FROM TO] [--title T]
Reads DIR/history.csv only (no rollsim code); --tau draws that stretch of time alone; @TAU0
draws that run from TAU0 on, at tau - TAU0, so that runs which reach the same state at
different times (a run started from another's state at TAU0) share the axis.
"""
import argparse
import csv

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_history(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {key: np.array([float(r[key]) if r[key] else np.nan for r in rows]) for key in rows[0]}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("out")
    parser.add_argument("runs", nargs="+", help="DIR, DIR=LABEL, DIR@TAU0 or DIR=LABEL@TAU0")
    parser.add_argument("--tau", nargs=2, type=float, metavar=("FROM", "TO"),
                        help="draw only FROM <= tau <= TO")
    parser.add_argument("--title", default="paper schedule",
                        help="what the runs fly, after the case in the title")
    args = parser.parse_args()
    fig, axes = plt.subplots(4, 1, figsize=(10, 11), sharex=True,
                             gridspec_kw={"height_ratios": [3, 2, 1, 1]})
    for run in args.runs:
        run, at, tau0 = run.rpartition("@") if "@" in run else (run, "", "0")
        path, _, label = run.partition("=")
        h = read_history(path + "/history.csv")
        if at:
            later = h["tau"] >= float(tau0)
            h = {key: values[later] for key, values in h.items()}
            h["tau"] = h["tau"] - float(tau0)
        if args.tau:
            shown = (h["tau"] >= args.tau[0]) & (h["tau"] <= args.tau[1])
            h = {key: values[shown] for key, values in h.items()}
        label = label or path
        axes[0].plot(h["tau"], h["phi_deg"], label=label)
        axes[1].plot(h["tau"], h["Cl"], label=label)
        axes[2].plot(h["tau"], h["delta_deg"], label=label)
        steps = h["tau"] > 0.0  # row 0 is the steady start, whose cycles are not a step's
        axes[3].plot(h["tau"][steps], h["inner_cycles"][steps], ".", markersize=2, label=label)
    axes[0].set_ylabel("roll angle phi [deg]")
    axes[1].set_ylabel("rolling moment C_l")
    axes[2].set_ylabel("elevon delta [deg]")
    axes[3].set_ylabel("inner cycles")
    axes[3].set_xlabel("convective time tau")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.axhline(0.0, color="k", linewidth=0.5)
    axes[0].legend(loc="best")
    axes[0].set_title(f"Free-to-roll delta wing, M = 0.5, alpha = 17 deg, {args.title}")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(args.out)


if __name__ == "__main__":
    main()
