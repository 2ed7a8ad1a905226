#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# `rollsim steady` end to end on the tiny grid, checked with python3's json module and h5py:
# the result line, the files, a restart from the written solution and the refusal of a bad
# flag. Usage: steady_cli_test.sh ROLLSIM_BINARY SCRATCH_DIRECTORY
set -euo pipefail
source "$(dirname "$0")/cli_common.sh" steady "$@"
rm -rf "$dir/out" "$dir/restart" "$dir/stdout" "$dir/stderr" "$dir/case.json" "$dir/case2.json"

# 1. A case file with flags on top; the last line of stdout is the JSON result.
cat >"$dir/case.json" <<'JSON'
{"name": "tiny steady", "grid": {"preset": "tiny"}, "steady": {"max_cycles": 40}}
JSON
"$rollsim" steady "$dir/case.json" --phi 10 --vis4 1.75 --out "$dir/out" >"$dir/stdout" \
  2>"$dir/stderr" || { cat "$dir/stderr" >&2; fail "rollsim steady exited with $?"; }
grep -q "^cycle " "$dir/stdout" || fail "no progress lines"
tail -n 1 "$dir/stdout" | python3 -c '
import json, math, sys
r = json.loads(sys.stdin.read())
for key in ["CL", "CD", "CY", "Cl", "Cm", "Cn", "cycles", "residual_drop_orders", "wall_s",
            "breakdown_port_x", "breakdown_starboard_x"]:
    assert key in r, "missing key " + key
assert r["cycles"] == 40, r["cycles"]
assert r["phi_deg"] == 10, r["phi_deg"]
assert 0.0 < r["CL"] < 2.0 and math.isfinite(r["Cl"]), r
assert r["Cl"] < 0.0, "a wing rolled starboard-up with its vortices intact rolls back: %g" % r["Cl"]
for side in ("port", "starboard"):
    b = r["breakdown"][side]
    assert sorted(b) == ["deceleration_x", "helicity_x", "reversed_flow_x", "total_pressure_x"], b
    assert all(x is None or 0.0 < x < 1.0 for x in b.values()), b
    assert b["reversed_flow_x"] == r["breakdown_%s_x" % side], (b, r)
' || fail "result line is wrong: $(tail -n 1 "$dir/stdout")"
for f in solution.h5 surface_cp.vtk solution.vts convergence.csv core_port.csv core_starboard.csv; do
  [ -s "$dir/out/$f" ] || fail "missing $dir/out/$f"
done
[ "$(wc -l <"$dir/out/convergence.csv")" -eq 41 ] || fail "convergence.csv lacks rows"
for side in port starboard; do
  [ "$(head -n 1 "$dir/out/core_$side.csv")" = \
    "x,y,z,axial_velocity,total_pressure_loss,helicity,core_radius" ] || fail "core_$side.csv header"
done

# 2. The solution file holds the resolved case (with the flags) and the state, for h5py alone.
/usr/bin/python3 - "$dir/out/solution.h5" <<'PY' || fail "solution.h5 content"
import json, sys
import h5py, numpy as np
with h5py.File(sys.argv[1], "r") as f:
    case = json.loads(f.attrs["case"])
    assert case["numerics"]["dissipation"]["vis4"] == 1.75
    assert case["steady"]["phi_deg"] == 10
    u = f["solution/U"][...]
    assert u.shape == (6, 16, 9, 5), u.shape
    assert np.all(u[..., 0] > 0) and np.all(np.isfinite(u))
    assert f["grid/x"].shape == (7, 17, 10)
PY

# 2b. The volume solution for ParaView, read without VTK: its points are the solution file's
#     nodes and its cell fields those of the state there.
/usr/bin/python3 - "$dir/out/solution.vts" "$dir/out/solution.h5" "$(dirname "$0")/../../scripts" <<'PY' ||
import json, sys
import h5py, numpy as np
sys.path.insert(0, sys.argv[3])
from vtk_xml import read_vts
v = read_vts(sys.argv[1])
with h5py.File(sys.argv[2], "r") as f:
    flow = json.loads(f.attrs["case"])["flow"]
    x = np.stack([f["grid/" + c][...] for c in "xyz"], axis=-1)
    u = f["solution/U"][...]
assert v["dims"] == (10, 17, 7), v["dims"]
assert np.array_equal(v["points"], x), "points are not the grid's nodes"
c = v["cells"]
assert list(c) == ["density", "velocity", "pressure", "mach", "total_pressure_loss", "helicity",
                   "vorticity"], list(c)
g, m_inf = flow["gamma"], flow["mach"]
rho = u[..., 0]
vel = u[..., 1:4] / rho[..., None]
p = (g - 1) * (u[..., 4] - 0.5 * rho * (vel**2).sum(-1))
speed = np.sqrt((vel**2).sum(-1))
mach = speed / np.sqrt(g * p / rho)
p_inf = 1 / (g * m_inf**2)  # the free stream has rho = 1 and |V| = 1
p0 = lambda p, m: p * (1 + 0.5 * (g - 1) * m**2) ** (g / (g - 1))
close = lambda a, b: np.allclose(a, b, rtol=1e-13, atol=1e-13)
assert np.array_equal(c["density"], rho)
assert close(c["velocity"], vel) and close(c["pressure"], p) and close(c["mach"], mach)
assert close(c["total_pressure_loss"], 1 - p0(p, mach) / p0(p_inf, m_inf))
w = c["vorticity"]
w_norm = np.sqrt((w**2).sum(-1))
assert np.all(np.isfinite(w)) and w_norm.max() > 1.0, w_norm.max()  # the vortices
h = (vel * w).sum(-1) / np.where(w_norm > 0, speed * w_norm, 1)
assert close(c["helicity"], h) and np.abs(c["helicity"]).max() <= 1
PY
  fail "solution.vts content"

# 3. Restarting from it continues the same solution: the first residual is far below a cold
#    start's.
cat >"$dir/case2.json" <<JSON
{"grid": {"preset": "tiny"}, "steady": {"max_cycles": 3, "phi_deg": 10,
 "restart": "$dir/out/solution.h5"}, "numerics": {"dissipation": {"vis4": 1.75}}}
JSON
"$rollsim" steady "$dir/case2.json" >"$dir/stdout" 2>"$dir/stderr" ||
  { cat "$dir/stderr" >&2; fail "restart exited with $?"; }
cold=$(sed -n 2p "$dir/out/convergence.csv" | cut -d, -f2)
warm=$(grep "^cycle *1/" "$dir/stdout" | awk '{print $4}')
python3 -c "import sys; sys.exit(0 if float('$warm') < 1e-2 * float('$cold') else 1)" ||
  fail "restart residual $warm is not far below the cold start's $cold"

# 4. A bad value is refused before any work, naming the case path.
if "$rollsim" steady --preset tiny --vis4 -1 >"$dir/stdout" 2>"$dir/stderr"; then
  fail "vis4 = -1 was accepted"
fi
grep -q "numerics.dissipation.vis4" "$dir/stderr" || fail "error does not name the path: $(cat "$dir/stderr")"

# 5. The smoother flag and a generic override reach the resolved case; a bad smoother is refused.
"$rollsim" steady --preset tiny --smoother lu-sgs --set numerics.lu_sgs.omega=1.5 --cycles 10 \
  --out "$dir/lu" >"$dir/stdout" 2>"$dir/stderr" ||
  { cat "$dir/stderr" >&2; fail "rollsim steady --smoother lu-sgs exited with $?"; }
/usr/bin/python3 - "$dir/lu/solution.h5" <<'PY' || fail "the LU-SGS case is not the resolved one"
import json, sys
import h5py
with h5py.File(sys.argv[1], "r") as f:
    numerics = json.loads(f.attrs["case"])["numerics"]
    assert numerics["smoother"] == "lu-sgs", numerics
    assert numerics["lu_sgs"]["omega"] == 1.5, numerics
PY
if "$rollsim" steady --preset tiny --smoother sor >"$dir/stdout" 2>"$dir/stderr"; then
  fail "smoother sor was accepted"
fi
grep -q "numerics.smoother" "$dir/stderr" || fail "error does not name the path: $(cat "$dir/stderr")"
echo "steady cli: ok"
