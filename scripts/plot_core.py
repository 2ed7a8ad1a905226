#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The leading-edge vortex cores of steady solutions (`rollsim steady --out DIR`): along x, the
velocity along the core u_a / |U_inf|, the core's total-pressure loss 1 - p0 / p0_inf, its
normalized helicity |H_n| and its radius, port and starboard, with the four breakdown criteria
of result.json (if DIR has one, as scripts/continuation.py writes) marked on each side.

Usage: scripts/plot_core.py OUT.png DIR [DIR=LABEL ...]
Reads DIR/core_port.csv, DIR/core_starboard.csv and DIR/result.json only (no rollsim code).
"""
import argparse
import csv
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

QUANTITIES = [("axial_velocity", "u_a / |U_inf|", 0.0),
              ("total_pressure_loss", "1 - p0 / p0_inf", None),
              ("helicity", "|H_n|", 0.5),
              ("core_radius", "core radius / c_r", None)]
CRITERIA = [("reversed_flow_x", "reversed flow", "v"), ("deceleration_x", "deceleration", "^"),
            ("total_pressure_x", "total-pressure jump", "s"), ("helicity_x", "helicity", "o")]


def read_core(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {key: [float(r[key]) for r in rows] for key in rows[0]} if rows else None


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("out")
    parser.add_argument("dirs", nargs="+", help="DIR or DIR=LABEL")
    args = parser.parse_args()
    fig, axes = plt.subplots(len(QUANTITIES), 2, figsize=(11, 10), sharex=True, sharey="row")
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for n, entry in enumerate(args.dirs):
        path, _, label = entry.partition("=")
        label = label or os.path.basename(os.path.normpath(path))
        colour = colours[n % len(colours)]
        result = {}
        if os.path.exists(os.path.join(path, "result.json")):
            with open(os.path.join(path, "result.json")) as f:
                result = json.load(f).get("breakdown", {})
        for column, side in enumerate(("port", "starboard")):
            core = read_core(os.path.join(path, f"core_{side}.csv"))
            if core is None:
                continue
            for row, (key, _, _) in enumerate(QUANTITIES):
                axes[row][column].plot(core["x"], core[key], color=colour,
                                       label=label if row == 0 and column == 0 else None)
            for key, name, marker in CRITERIA:
                x = result.get(side, {}).get(key)
                if x is not None:
                    axes[0][column].plot([x], [0.0], marker, color=colour, markersize=8,
                                         label=name if n == 0 else None)
    for row, (_, name, level) in enumerate(QUANTITIES):
        axes[row][0].set_ylabel(name)
        for column in range(2):
            if level is not None:
                axes[row][column].axhline(level, color="grey", linewidth=0.7)
            axes[row][column].grid(alpha=0.3)
    for column, side in enumerate(("port", "starboard")):
        axes[0][column].set_title(f"{side} vortex core")
        axes[-1][column].set_xlabel("x / c_r")
    axes[0][0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)


if __name__ == "__main__":
    main()
