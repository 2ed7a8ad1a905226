#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""How well a steady solution resolves its leading-edge vortex cores, and how much of the JST
dissipation acts inside them: at the stations nearest x / c_r = 0.5, 0.7, 0.9, per side, the
cells across the core (the cells of the station plane within the core radius of the core
centre, as a diameter: 2 sqrt(N / pi)) and, over those cells, the JST pressure sensor
nu = |p+ - 2p + p-| / (p+ + 2p + p-) (the largest of the i, j and k directions), the
second-difference coefficient eps2 = vis2 nu and the fourth-difference one
eps4 = max(0, vis4 / 64 - eps2). Where eps2 exceeds vis4 / 64 the fourth difference is off and
the first-order second difference alone damps the core.

For a Roe-MUSCL solution (numerics.scheme roe-muscl) the same planes give instead van Albada's
smoothness factor s of the MUSCL reconstruction (flux/muscl.hpp), s = max(0, (2 D- D+ + eps) /
(D-^2 + D+^2 + eps)) with D-, D+ the primitive differences on either side of a cell: 1 where the
data are smooth (the unlimited third-order face value), 0 at an extremum (first order). Per cell
and primitive variable the least s over the three directions, its mean over the core and the
share of core cells where it is below 1/2; the planes show it for u and p.

Usage: scripts/core_dissipation.py [--plot OUT.png] [--json OUT.json] DIR [DIR=LABEL ...]
Reads DIR/solution.h5 and DIR/core_{port,starboard}.csv (`rollsim steady --out DIR`); the case
in solution.h5 gives vis2 and vis4. The plot shows the sensor and eps2 / kappa4 in the three
planes of the first DIR with the core circles.
"""
import argparse
import csv
import json
import os

import h5py
import numpy as np

STATIONS = (0.5, 0.7, 0.9)


def load(path):
    with h5py.File(os.path.join(path, "solution.h5"), "r") as f:
        nodes = np.stack([f["grid/" + c][...] for c in "xyz"], axis=-1)  # (nk, nj, ni, 3)
        U = f["solution/U"][...]  # (nk-1, nj-1, ni-1, 5)
        case = json.loads(f.attrs["case"])
    gamma = case["flow"]["gamma"]
    rho = U[..., 0]
    vel = U[..., 1:4] / rho[..., None]
    p = (gamma - 1.0) * (U[..., 4] - 0.5 * rho * (vel ** 2).sum(-1))
    W = np.concatenate([rho[..., None], vel, p[..., None]], axis=-1)
    centres = 0.125 * sum(nodes[a:nodes.shape[0] - 1 + a, b:nodes.shape[1] - 1 + b,
                                c:nodes.shape[2] - 1 + c]
                          for a in (0, 1) for b in (0, 1) for c in (0, 1))
    cores = {}
    for side in ("port", "starboard"):
        with open(os.path.join(path, f"core_{side}.csv")) as f:
            rows = list(csv.DictReader(f))
        cores[side] = {k: np.array([float(r[k]) for r in rows]) for k in rows[0]} if rows else None
    return case, W, nodes, centres, cores


def per_direction(field, cell_value, boundary_value, combine):
    """combine over the three directions of cell_value(minus, centre, plus), a cell function of
    the neighbours along a direction; boundary_value in the boundary cells of a direction, whose
    faces take ghost cells this file does not hold."""
    result = None
    for axis in range(3):
        v = cell_value(np.roll(field, 1, axis), field, np.roll(field, -1, axis))
        edge = [slice(None)] * 3
        for end in (0, -1):
            edge[axis] = end
            v[tuple(edge)] = boundary_value
        result = v if result is None else combine(result, v)
    return result


def sensor(p):
    """The largest of the three directions' cell sensors; 0 in the boundary cells."""
    return per_direction(p, lambda m, c, q: np.abs(q + m - 2.0 * c) / (q + m + 2.0 * c), 0.0,
                         np.maximum)


def van_albada_least(W, epsilon):
    """Per cell and primitive variable the least van Albada factor over the directions; 1 in the
    boundary cells."""
    def factor(m, c, q):
        d_minus, d_plus = c - m, q - c
        return np.maximum((2.0 * d_minus * d_plus + epsilon)
                          / (d_minus ** 2 + d_plus ** 2 + epsilon), 0.0)
    return per_direction(W, factor, 1.0, np.minimum)


def is_upwind(case):
    return case["numerics"]["scheme"] == "roe-muscl"


def station_rows(centres, cores, statistics):
    """Per station and side: the core's size and cells, and statistics(i, inside), a dict of
    figures over the core cells of station plane i (only where the core has cells)."""
    out = []
    for x_target in STATIONS:
        for side, core in cores.items():
            if core is None or core["x"].size == 0:
                continue
            n = int(np.argmin(np.abs(core["x"] - x_target)))
            c = np.array([core["x"][n], core["y"][n], core["z"][n]])
            i = int(np.argmin(np.abs(centres[0, :, :, 0].mean(axis=0) - c[0])))
            inside = np.linalg.norm(centres[:, :, i, 1:] - c[1:], axis=-1) <= core["core_radius"][n]
            count = int(inside.sum())
            row = {"x_target": x_target, "side": side, "x": float(c[0]), "i": i,
                   "core_radius": float(core["core_radius"][n]), "cells_in_core": count,
                   "cells_across": float(2.0 * np.sqrt(count / np.pi)),
                   "total_pressure_loss": float(core["total_pressure_loss"][n])}
            if count:
                row.update(statistics(i, inside))
            out.append(row)
    return out


PRIMITIVES = ("rho", "u", "v", "w", "p")


def limiter_analysis(centres, cores, s_var):
    def statistics(i, inside):
        row = {}
        for v, name in enumerate(PRIMITIVES):
            here = s_var[:, :, i, v][inside]
            row[f"s_mean_{name}"] = float(here.mean())
            row[f"share_s_below_half_{name}"] = float((here < 0.5).mean())
        return row
    return station_rows(centres, cores, statistics)


def station_analysis(case, centres, cores, nu):
    diss = case["numerics"]["dissipation"]
    kappa2, kappa4 = diss["vis2"], diss["vis4"] / 64.0
    eps2 = kappa2 * nu
    eps4 = np.maximum(0.0, kappa4 - eps2)

    def statistics(i, inside):
        return {"nu_max": float(nu[:, :, i][inside].max()),
                "nu_mean": float(nu[:, :, i][inside].mean()),
                "eps2_over_kappa4_max": float(eps2[:, :, i][inside].max() / kappa4),
                "eps2_over_kappa4_mean": float(eps2[:, :, i][inside].mean() / kappa4),
                "share_eps4_off": float((eps4[:, :, i][inside] == 0.0).mean())}
    return station_rows(centres, cores, statistics), kappa2, kappa4


def plot(out_png, label, nodes, panels, rows):
    """panels: (field per cell, name, upper end of the colour scale or None for its maximum)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle
    fig, axes = plt.subplots(2, len(STATIONS), figsize=(15, 8))
    for col, x_target in enumerate(STATIONS):
        here = [r for r in rows if r["x_target"] == x_target]
        if not here:
            continue
        i = here[0]["i"]
        # The cells of station i lie between node planes i and i + 1: their mean is the frame.
        y = 0.5 * (nodes[:, :, i, 1] + nodes[:, :, i + 1, 1])
        z = 0.5 * (nodes[:, :, i, 2] + nodes[:, :, i + 1, 2])
        k_top = nodes.shape[0] // 2
        for row, (volume, name, vmax) in enumerate(panels):
            field = volume[:, :, i]
            ax = axes[row][col]
            m = ax.pcolormesh(y[:k_top + 1], z[:k_top + 1], field[:k_top], shading="flat",
                              vmin=0.0, vmax=vmax if vmax else max(field[:k_top].max(), 1e-12),
                              cmap="viridis")
            fig.colorbar(m, ax=ax, shrink=0.8)
            for r in here:
                circle = Circle((r["core_y"], r["core_z"]), r["core_radius"], fill=False,
                                color="red", linewidth=1.2)
                ax.add_patch(circle)
            ax.set_aspect("equal")
            half_span = 0.46631 * here[0]["x"]
            ax.set_xlim(-1.05 * half_span, 1.05 * half_span)
            ax.set_ylim(-0.02, 0.45 * half_span)
            ax.set_title(f"{label}: x/c_r = {here[0]['x']:.3f}, {name}", fontsize=9)
            ax.set_xlabel("y / c_r")
            ax.set_ylabel("z / c_r")
    fig.tight_layout()
    fig.savefig(out_png, dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dirs", nargs="+", help="DIR or DIR=LABEL")
    ap.add_argument("--plot", help="PNG of the first DIR's planes")
    ap.add_argument("--json", help="write the table as JSON")
    a = ap.parse_args()
    table = {}
    for n, entry in enumerate(a.dirs):
        path, _, label = entry.partition("=")
        label = label or os.path.basename(os.path.normpath(path))
        case, W, nodes, centres, cores = load(path)
        if is_upwind(case):
            epsilon = case["numerics"]["upwind"]["limiter_epsilon"]
            s_var = van_albada_least(W, epsilon)
            rows = limiter_analysis(centres, cores, s_var)
            panels = [(s_var[..., 1], "van Albada s of u", 1.0),
                      (s_var[..., 4], "van Albada s of p", 1.0)]
            heading = f"Roe-MUSCL, limiter epsilon {epsilon:g}"
        else:
            nu = sensor(W[..., 4])
            rows, kappa2, kappa4 = station_analysis(case, centres, cores, nu)
            panels = [(nu, "JST sensor nu", None), (kappa2 * nu / kappa4, "eps2 / kappa4", 2.0)]
            heading = f"vis2 {kappa2}, vis4/64 {kappa4:.5f}"
        for r in rows:
            core = cores[r["side"]]
            m = int(np.argmin(np.abs(core["x"] - r["x_target"])))
            r["core_y"], r["core_z"] = float(core["y"][m]), float(core["z"][m])
        table[label] = rows
        print(f"{label} ({case['grid']['preset']}, {heading})")
        for r in rows:
            extra = ""
            if r["cells_in_core"] and is_upwind(case):
                extra = ("  van Albada s mean (share below 0.5): "
                         + " ".join(f"{n} {r['s_mean_' + n]:.2f} "
                                    f"({100 * r['share_s_below_half_' + n]:.0f} %)"
                                    for n in PRIMITIVES))
            elif r["cells_in_core"]:
                extra = (f"  nu max {r['nu_max']:.4f} mean {r['nu_mean']:.4f}  eps2/kappa4 max "
                         f"{r['eps2_over_kappa4_max']:.2f} mean {r['eps2_over_kappa4_mean']:.2f}"
                         f"  eps4 off in {100 * r['share_eps4_off']:.0f} %")
            print(f"  x {r['x']:.3f} {r['side']:9s} radius {r['core_radius']:.4f}  "
                  f"cells across {r['cells_across']:4.1f}{extra}")
        if a.plot and n == 0:
            plot(a.plot, label, nodes, panels, rows)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(table, f, indent=1)


if __name__ == "__main__":
    main()
