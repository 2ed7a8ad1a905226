#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Pictures of a rollsim grid file: cross-sections, the symmetry plane and the body surface.

Usage: scripts/plot_grid.py GRID.h5 OUT.png [--stations I,I,...]
Reads the HDF5 layout of solver/grid/README.md with h5py only (no rollsim code).
"""
import argparse
import os

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("grid")
    ap.add_argument("out")
    ap.add_argument("--stations", help="station indices i for cross-sections")
    args = ap.parse_args()

    with h5py.File(args.grid, "r") as f:
        g = f["grid"]
        x, y, z = g["x"][...], g["y"][...], g["z"][...]  # [k][j][i]
        i_te = int(g.attrs["i_trailing_edge"])
        j_top = int(g.attrs["j_upper_symmetry"])
        delta = float(g.attrs["delta_deg"])
        j_tip = int(g.attrs["j_starboard_tip"])
        cut = int(g.attrs["cut_cells"])
    nk, nj, ni = x.shape
    stations = ([int(s) for s in args.stations.split(",")] if args.stations
                else [i_te // 2, (3 * i_te) // 4, i_te])

    fig, axes = plt.subplots(2, 3, figsize=(16, 10))
    panels = [(axes[0, 0], stations[0]), (axes[0, 1], stations[1]), (axes[0, 2], stations[2])]
    for ax, i in panels:
        xs = x[0, 0, i]
        for k in range(nk):
            ax.plot(y[k, :, i], z[k, :, i], "b-", lw=0.3)
        for j in range(nj):
            ax.plot(y[:, j, i], z[:, j, i], "r-", lw=0.3)
        ax.plot(y[0, :, i], z[0, :, i], "k-", lw=1.0)
        span = max(abs(y[0, :, i]).max(), 0.05)
        ax.set_xlim(-1.3 * span, 1.3 * span)
        ax.set_ylim(-0.6 * span, 0.6 * span)
        ax.set_aspect("equal")
        ax.set_title(f"station i={i} (body x = {xs:.3f})")
        ax.set_xlabel("y / c_r")
        ax.set_ylabel("z / c_r")

    # Upper and lower surface lines at mid-span of the starboard elevon: hinge and trailing edge.
    ax = axes[1, 0]
    j_upper = j_tip - cut // 2
    j_lower = j_tip + cut // 2
    for j in (j_upper, j_lower):
        for k in range(nk):
            ax.plot(x[k, j, :], z[k, j, :], "b-", lw=0.3)
        for i in range(ni):
            ax.plot(x[:, j, i], z[:, j, i], "r-", lw=0.3)
        ax.plot(x[0, j, :], z[0, j, :], "k-", lw=1.0)
    ax.set_xlim(0.75, 1.25)
    ax.set_ylim(-0.15, 0.15)
    ax.set_aspect("equal")
    ax.set_title(f"elevon and wake cut near y = {y[0, j_upper, i_te]:.3f}")
    ax.set_xlabel("x / c_r")
    ax.set_ylabel("z / c_r")

    ax = axes[1, 1]
    for j in (0, j_top):
        for k in range(nk):
            ax.plot(x[k, j, :], z[k, j, :], "b-", lw=0.3)
        for i in range(ni):
            ax.plot(x[:, j, i], z[:, j, i], "r-", lw=0.3)
    ax.set_xlim(-0.5, 1.6)
    ax.set_ylim(-0.6, 0.6)
    ax.set_aspect("equal")
    ax.set_title("symmetry plane (C about the apex)")
    ax.set_xlabel("x / c_r")
    ax.set_ylabel("z / c_r")

    ax = axes[1, 2]
    for j in range(j_top // 2, 3 * j_top // 2 + 1):
        ax.plot(x[0, j, :], y[0, j, :], "r-", lw=0.3)
    for i in range(ni):
        ax.plot(x[0, j_top // 2:3 * j_top // 2 + 1, i], y[0, j_top // 2:3 * j_top // 2 + 1, i],
                "b-", lw=0.3)
    ax.set_xlim(-0.05, 1.6)
    ax.set_aspect("equal")
    ax.set_title("upper surface and wake cut (k = 0)")
    ax.set_xlabel("x / c_r")
    ax.set_ylabel("y / c_r")

    fig.suptitle(f"{os.path.basename(args.grid)}: {ni} x {nj} x {nk} points, delta = {delta:g} deg")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)


if __name__ == "__main__":
    main()
