#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Convergence histories of several steady runs side by side: the residual drop and C_l per W
cycle of each `rollsim steady --out DIR` (as bench/run_steady_table.sh writes them), one panel
pair per grid preset.

Usage: scripts/plot_convergence.py OUT.png DIR ...
Reads DIR/convergence.csv and the resolved case in DIR/solution.h5 (h5py, no rollsim code).
"""
import argparse
import csv
import json
import os

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_run(directory):
    with open(os.path.join(directory, "convergence.csv")) as f:
        rows = list(csv.DictReader(f))
    with h5py.File(os.path.join(directory, "solution.h5"), "r") as f:
        case = json.loads(f.attrs["case"])
    residual = np.array([float(r["residual"]) for r in rows])
    return {
        "preset": case["grid"]["preset"],
        "attitude": (case["steady"]["delta_deg"], case["steady"]["phi_deg"]),
        "label": "phi %g, delta %g" % (case["steady"]["phi_deg"], case["steady"]["delta_deg"]),
        "scheme": "%s, %s" % (case["numerics"]["scheme"], case["numerics"]["smoother"]),
        "cycle": np.array([int(r["cycle"]) for r in rows]),
        "drop": np.log10(residual[0] / residual),
        "Cl": np.array([float(r["Cl"]) for r in rows]),
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out")
    parser.add_argument("dirs", nargs="+")
    args = parser.parse_args()
    runs = [read_run(d) for d in args.dirs]
    presets = list(dict.fromkeys(r["preset"] for r in runs))
    fig, axes = plt.subplots(2, len(presets), figsize=(6 * len(presets), 7), squeeze=False,
                             sharex="col")
    for column, preset in enumerate(presets):
        drop, cl = axes[0][column], axes[1][column]
        mine = sorted((r for r in runs if r["preset"] == preset), key=lambda r: r["attitude"])
        for r in mine:
            drop.plot(r["cycle"], r["drop"], label=r["label"], lw=1.2)
            cl.plot(r["cycle"], r["Cl"], label=r["label"], lw=1.2)
        drop.set_title("%s grid (%s)" % (preset, mine[0]["scheme"]))
        drop.set_ylabel("residual drop [orders]")
        drop.axhline(4.0, color="0.6", lw=0.8, ls="--")
        drop.axhline(6.0, color="0.6", lw=0.8, ls="--")
        drop.grid(alpha=0.3)
        drop.legend(fontsize=8)
        cl.set_xlabel("W cycle")
        cl.set_ylabel("C_l")
        cl.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)


if __name__ == "__main__":
    main()
