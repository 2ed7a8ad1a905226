#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The leading-edge vortices in cross-flow planes: total-pressure loss 1 - p0 / p0_inf over the
wing at a few stations x / c_r, with the line where the velocity along the wing's axis is zero
(inside it the flow runs upstream: a burst vortex). One row per volume file (`rollsim steady
--out` writes solution.vts, `rollsim run` snapshots/solution_tau_*.vts), seen from behind in the
frame of the file: a steady solution's is the wing's (the free stream rolled), a run's the
inertial one (the wing rolled).

Usage: scripts/plot_crossflow.py OUT.png FILE.vts[=LABEL] ... [--stations 0.5 0.7 0.9]
Reads the .vts files with scripts/vtk_xml.py (numpy only, no VTK).
"""
import argparse
import os
import sys

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from vtk_xml import read_vts  # noqa: E402

SEMI_SPAN_PER_X = np.tan(np.radians(25.0))  # the 65 deg leading-edge sweep
LOSS_RANGE = (0.0, 0.5)


def station_slice(volume, x_station):
    """The i plane whose wall nodes lie nearest x_station: node (y, z) and cell values."""
    points = volume["points"]  # (nk, nj, ni, 3)
    wall_x = points[0, :, :, 0].mean(axis=0)
    i = int(np.argmin(np.abs(wall_x - x_station)))
    i = min(i, points.shape[2] - 2)  # a cell plane lies between node planes i and i + 1
    nodes = points[:, :, i, :]
    cells = {name: values[:, :, i] for name, values in volume["cells"].items()}
    return float(wall_x[i]), nodes, cells


def cell_centres(nodes):
    return 0.25 * (nodes[:-1, :-1] + nodes[1:, :-1] + nodes[:-1, 1:] + nodes[1:, 1:])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out")
    ap.add_argument("files", nargs="+", help="FILE.vts or FILE.vts=LABEL")
    ap.add_argument("--stations", type=float, nargs="+", default=[0.5, 0.7, 0.9])
    args = ap.parse_args()

    rows = [f.split("=", 1) if "=" in f else (f, f) for f in args.files]
    fig, axes = plt.subplots(len(rows), len(args.stations), squeeze=False, layout="constrained",
                             figsize=(3.2 * len(args.stations) + 1.0, 2.0 * len(rows) + 0.3))
    mesh = None
    for r, (path, label) in enumerate(rows):
        volume = read_vts(path)
        for c, station in enumerate(args.stations):
            ax = axes[r][c]
            x, nodes, cells = station_slice(volume, station)
            s = SEMI_SPAN_PER_X * x
            mesh = ax.pcolormesh(nodes[..., 1] / s, nodes[..., 2] / s,
                                 cells["total_pressure_loss"], cmap="magma_r",
                                 vmin=LOSS_RANGE[0], vmax=LOSS_RANGE[1], shading="flat")
            centres = cell_centres(nodes)
            axial = cells["velocity"][..., 0]
            if axial.min() < 0.0 < axial.max():
                ax.contour(centres[..., 1] / s, centres[..., 2] / s, axial, levels=[0.0],
                           colors="cyan", linewidths=1.0)
            ax.plot(nodes[0, :, 1] / s, nodes[0, :, 2] / s, color="k", linewidth=0.8)
            ax.set_xlim(-1.3, 1.3)
            ax.set_ylim(-0.5, 1.0)
            ax.set_aspect("equal")
            ax.set_title(f"{label}\nx / c_r = {x:.2f}" if c == 0 else f"x / c_r = {x:.2f}",
                         fontsize=8)
            ax.tick_params(labelsize=7)
            if r == len(rows) - 1:
                ax.set_xlabel("y / s(x)  (port < 0 < starboard)", fontsize=7)
            if c == 0:
                ax.set_ylabel("z / s(x)", fontsize=7)
    fig.colorbar(mesh, ax=axes, shrink=0.8, label="1 - p0 / p0_inf (cyan: u_x = 0)")
    fig.savefig(args.out, dpi=110)
    print(args.out)


if __name__ == "__main__":
    main()
