#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Pictures of a steady solution written by `rollsim steady --out DIR`: the convergence history
(residual, C_L and C_l per cycle) and the upper-surface pressure coefficient over the planform.

Usage: scripts/plot_steady.py DIR [OUT.png]   (default DIR/steady.png)
Reads DIR/convergence.csv and DIR/solution.h5 with numpy and h5py only (no rollsim code).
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


def read_convergence(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {key: np.array([float(r[key]) for r in rows]) for key in rows[0]}


def upper_surface_cp(path):
    """Node x, y of the upper wing surface and C_p of its wall cells (first cell values)."""
    with h5py.File(path, "r") as f:
        case = json.loads(f.attrs["case"])
        u = f["solution/U"][...]  # [k][j][i][5]
        x, y = f["grid/x"][0], f["grid/y"][0]  # body surface nodes [j][i]
    gamma, mach = case["flow"]["gamma"], case["flow"]["mach"]
    rho = u[0, :, :, 0]
    kinetic = 0.5 * (u[0, :, :, 1] ** 2 + u[0, :, :, 2] ** 2 + u[0, :, :, 3] ** 2) / rho
    p = (gamma - 1.0) * (u[0, :, :, 4] - kinetic)
    cp = (p - 1.0 / (gamma * mach * mach)) / 0.5  # rho_inf = |u_inf| = 1
    q = u.shape[1] // 4
    i_te = int(np.argmin(np.abs(x[0] - 1.0)))  # the trailing-edge station
    # Port tip (j = q) over the top to the starboard tip (3q), apex to trailing edge.
    return x[q:3 * q + 1, :i_te + 1], y[q:3 * q + 1, :i_te + 1], cp[q:3 * q, :i_te], case


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("dir")
    ap.add_argument("out", nargs="?")
    args = ap.parse_args()
    out = args.out or os.path.join(args.dir, "steady.png")

    conv = read_convergence(os.path.join(args.dir, "convergence.csv"))
    xn, yn, cp, case = upper_surface_cp(os.path.join(args.dir, "solution.h5"))

    fig, (ax_r, ax_c, ax_p) = plt.subplots(1, 3, figsize=(16, 5))
    ax_r.semilogy(conv["cycle"], conv["residual"] / conv["residual"][0], "k-")
    ax_r.set_xlabel("multigrid cycle")
    ax_r.set_ylabel("density residual / first")
    ax_r.grid(True, which="both", alpha=0.3)
    ax_r.set_title("convergence")
    ax_c.plot(conv["cycle"], conv["CL"], label="C_L")
    ax_c.plot(conv["cycle"], conv["Cl"], label="C_l")
    ax_c.set_xlabel("multigrid cycle")
    ax_c.legend()
    ax_c.grid(True, alpha=0.3)
    ax_c.set_title("forces during convergence")
    mesh = ax_p.pcolormesh(yn, xn, cp, cmap="viridis_r", shading="flat")
    ax_p.set_aspect("equal")
    ax_p.invert_yaxis()
    ax_p.set_xlabel("y / c_r (starboard right)")
    ax_p.set_ylabel("x / c_r")
    ax_p.set_title("upper-surface C_p")
    fig.colorbar(mesh, ax=ax_p, label="C_p")
    s = case["steady"]
    fig.suptitle("%s grid, %s, phi %g deg, delta %g deg" % (
        case["grid"]["preset"], case["numerics"]["scheme"], s["phi_deg"], s["delta_deg"]))
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print("wrote", out)


if __name__ == "__main__":
    main()
