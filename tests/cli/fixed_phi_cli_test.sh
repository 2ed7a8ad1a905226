#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# scripts/fixed_phi.py on the tiny grid: a converged steady point flown in time at its fixed phi
# stays where it is; with the elevons held at another deflection it moves to that deflection's
# steady state; a second call solves nothing again; at phi 0, where C_l is zero by symmetry, the
# inner iteration still runs to its residual rule. Usage: fixed_phi_cli_test.sh ROLLSIM SCRATCH
set -euo pipefail
source "$(dirname "$0")/cli_common.sh" fixed_phi "$@"
rm -rf "$dir"/*
cat >"$dir/case.json" <<'JSON'
{"name": "tiny fixed phi", "grid": {"preset": "tiny"},
 "steady": {"max_cycles": 200, "residual_drop": 6.0},
 "time": {"dtau": 0.5, "inner_max_cycles": 30, "inner_residual_drop": 2.0}}
JSON
script="$(dirname "$0")/../../scripts/fixed_phi.py"
for delta in 0 3; do
  "$rollsim" steady "$dir/case.json" --phi 6 --delta $delta --out "$dir/steady$delta" |
    tail -n 1 >"$dir/steady$delta.json" || fail "steady at delta $delta"
done
fly() {
  /usr/bin/python3 "$script" --rollsim "$rollsim" --case "$dir/case.json" --phi 6 --delta "$1" \
    --start "$dir/steady0/solution.h5" --out "$dir/fixed$1" --tau 5
}
fly 0 >"$dir/fixed0.json" || fail "fixed_phi at delta 0 failed"
"$rollsim" steady "$dir/case.json" --phi 0 --set steady.max_cycles=10 --out "$dir/symmetric" \
  >/dev/null || fail "steady at phi 0"
/usr/bin/python3 "$script" --rollsim "$rollsim" --case "$dir/case.json" --phi 0 \
  --start "$dir/symmetric/solution.h5" --out "$dir/fixed_symmetric" --tau 2 \
  >"$dir/fixed_symmetric.json" || fail "fixed_phi at phi 0 failed"
fly 3 >"$dir/fixed3.json" || fail "fixed_phi at delta 3 failed"
before=$(md5sum <"$dir/fixed0/history.csv")
fly 0 >"$dir/again.json" || fail "the second call failed"
[ "$(md5sum <"$dir/fixed0/history.csv")" = "$before" ] || fail "the second call ran again"
cmp -s "$dir/fixed0.json" "$dir/again.json" || fail "the second call summarises otherwise"
/usr/bin/python3 - "$dir" <<'PY' || fail "the summaries"
import csv, json, sys
d = sys.argv[1]
steady = {n: json.load(open(f"{d}/steady{n}.json"))["Cl"] for n in (0, 3)}
fixed = {n: json.load(open(f"{d}/fixed{n}.json")) for n in (0, 3)}
assert json.load(open(f"{d}/fixed0/summary.json")) == fixed[0]
s = fixed[0]
assert s["from_tau"] == 1.25 and s["to_tau"] == 5.0 and s["steps"] == 8, s
cl = s["Cl"]
assert cl["min"] <= cl["mean"] <= cl["max"], cl
# From its converged steady state the flow does not move (to the inner convergence).
assert abs(cl["mean"] - steady[0]) < 1e-4 * abs(steady[0]), (cl, steady)
assert cl["max"] - cl["min"] < 1e-4 * abs(steady[0]), cl
assert s["breakdown_port_x"] == {"mean": None, "min": None, "max": None, "share": 0.0}, s
# At phi 0 the steps are not cut short by the C_l-change rule (C_l stays zero by symmetry).
sym = json.load(open(f"{d}/fixed_symmetric.json"))
assert abs(sym["Cl"]["max"]) < 1e-10 and sym["inner_cycles_mean"] > 3.0, sym
# Held at 3 deg the elevons take C_l to the steady value at 3 deg.
rows = list(csv.DictReader(open(f"{d}/fixed3/history.csv")))
assert all(float(r["delta_deg"]) == 3.0 and float(r["phi_deg"]) == 6.0 for r in rows), rows
last = float(rows[-1]["Cl"])
assert abs(last - steady[3]) < 0.02 * abs(steady[3] - steady[0]), (last, steady)
PY
echo "fixed_phi cli: ok"
