#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The flow of a run's checkpoint as a steady solution file, so that a fixed-attitude run
(scripts/fixed_phi.py) or a steady point can start from a state the wing reached in time, such as
a burst equilibrium, rather than from one the steady iteration reaches.

A checkpoint holds the conserved variables in the wind frame of the pose it was written at; a
solution file holds them in body axes (the run rolls them to its own attitude when it starts). So
the momentum is rolled back by the checkpoint's phi; density and energy are unchanged. The grid
nodes are those of `rollsim grid` for the same grid and the checkpoint's elevon deflection.

    scripts/solution_from_checkpoint.py CHECKPOINT.h5 --out solution.h5 [--rollsim build/bin/rollsim]
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np


def body_axes(U, phi):
    """U[..., 5] (rho, rho u, rho v, rho w, rho E) in the wind frame of roll angle phi [rad],
    in body axes: the inverse of grid::roll_about_x."""
    out = U.copy()
    c, s = math.cos(phi), math.sin(phi)
    out[..., 2] = c * U[..., 2] + s * U[..., 3]
    out[..., 3] = -s * U[..., 2] + c * U[..., 3]
    return out


def grid_nodes(rollsim, case, delta_deg):
    """The nodes (x, y, z as [nk][nj][ni]) of the case's grid at delta_deg, from `rollsim grid`."""
    g = case["grid"]
    cmd = [rollsim, "grid", "--delta", repr(delta_deg), "--farfield", repr(g["farfield_upstream"]),
           "--wake", repr(g["wake_length"])]
    if g.get("dims"):
        cmd += ["--dims"] + [str(n) for n in g["dims"]]
    else:
        cmd += ["--preset", g["preset"]]
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "grid.h5")
        subprocess.run(cmd + ["--out", path], check=True, stdout=subprocess.DEVNULL)
        with h5py.File(path, "r") as f:
            return {name: f[f"/grid/{name}"][...] for name in ("x", "y", "z")}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("checkpoint")
    ap.add_argument("--out", required=True)
    ap.add_argument("--rollsim", default="build/bin/rollsim")
    args = ap.parse_args()

    with h5py.File(args.checkpoint, "r") as f:
        if f.attrs.get("kind") != "rollsim checkpoint":
            sys.exit(f"{args.checkpoint}: not a rollsim checkpoint (kind {f.attrs.get('kind')!r})")
        case_json = f.attrs["case"]
        fingerprint = f.attrs["fingerprint"]
        phi, delta_deg = (float(v) for v in f["/grid/pose"][...])
        U = body_axes(f["/flow/U"][...], phi)
        tau = float(f.attrs["tau"])
    nodes = grid_nodes(args.rollsim, json.loads(case_json), delta_deg)
    if nodes["x"].shape != tuple(n + 1 for n in U.shape[:3]):
        sys.exit(f"{args.checkpoint}: grid {nodes['x'].shape} does not fit U {U.shape}")

    tmp = args.out + ".tmp"
    with h5py.File(tmp, "w") as f:
        f.attrs["kind"] = "rollsim steady solution"
        f.attrs["layout_version"] = np.int64(1)
        f.attrs["case"] = case_json
        f.attrs["case_fingerprint"] = fingerprint
        # Not a steady iteration: no cycles and no residual drop to report.
        f.attrs["cycles"] = np.int64(0)
        f.attrs["residual_drop_orders"] = 0.0
        f.attrs["from_checkpoint"] = f"{os.path.abspath(args.checkpoint)} (tau {tau})"
        for name, values in nodes.items():
            f.create_dataset(f"/grid/{name}", data=values)
        f.create_dataset("/solution/U", data=U)
    os.replace(tmp, args.out)
    print(f"{args.out}: tau {tau}, phi {math.degrees(phi):.3f} deg, delta {delta_deg} deg")


if __name__ == "__main__":
    main()
