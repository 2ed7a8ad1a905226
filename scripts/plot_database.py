#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""An aerodynamic database (`rollsim database --out DIR`): C_l against phi for each elevon
deflection, the sweep upwards solid and downwards dashed, so that where they part (static
hysteresis of vortex breakdown) shows; below, where each leading-edge vortex breaks down along
the sweeps at delta = 0.

Usage: scripts/plot_database.py OUT.png DIR [DIR=LABEL ...]
Reads DIR/points.csv only (no rollsim code).
"""
import argparse
import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_points(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def value(text):
    return float(text) if text else float("nan")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("out")
    parser.add_argument("databases", nargs="+", help="DIR or DIR=LABEL")
    args = parser.parse_args()
    fig, (cl_axis, burst_axis) = plt.subplots(2, 1, figsize=(9, 9), sharex=True,
                                              gridspec_kw={"height_ratios": [3, 2]})
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    n = 0
    any_breakdown = False
    for database in args.databases:
        path, _, label = database.partition("=")
        points = read_points(path + "/points.csv")
        prefix = f"{label} " if label else ""
        for delta in sorted({float(p["delta_deg"]) for p in points}):
            colour = colours[n % len(colours)]
            n += 1
            for sweep, style in (("up", "-o"), ("down", "--s")):
                rows = sorted((p for p in points
                               if p["sweep"] == sweep and float(p["delta_deg"]) == delta),
                              key=lambda p: float(p["phi_deg"]))
                phi = [float(p["phi_deg"]) for p in rows]
                cl_axis.plot(phi, [float(p["Cl"]) for p in rows], style, color=colour,
                             markersize=4, label=f"{prefix}delta {delta:+g}, {sweep}")
                if delta == 0:
                    for side, marker in (("port", "^"), ("starboard", "v")):
                        x = [value(p[f"breakdown_{side}_x"]) for p in rows]
                        any_breakdown = any_breakdown or any(v == v for v in x)
                        burst_axis.plot(phi, x,
                                        style.replace("o", marker).replace("s", marker),
                                        color=colours[(n + (side == "starboard")) % len(colours)],
                                        markersize=5, label=f"{prefix}{side}, {sweep}")
    cl_axis.axhline(0.0, color="k", linewidth=0.6)
    cl_axis.set_ylabel("rolling moment C_l")
    cl_axis.set_title("Steady C_l: up sweep solid, down sweep dashed")
    cl_axis.legend(fontsize=7, ncol=3)
    cl_axis.grid(alpha=0.3)
    burst_axis.set_ylabel("vortex breakdown x/c_r (delta 0)")
    burst_axis.set_xlabel("roll angle phi [deg]")
    burst_axis.set_ylim(0.0, 1.05)
    if not any_breakdown:
        burst_axis.text(0.5, 0.5, "neither vortex breaks down over the wing at any point",
                        transform=burst_axis.transAxes, ha="center", color="0.4")
    burst_axis.legend(fontsize=7, ncol=2)
    burst_axis.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)


if __name__ == "__main__":
    main()
