#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# `rollsim database` end to end on the tiny grid, checked with python3's json module and h5py:
# the progress and result lines, database.h5, points.csv and table.json, a resume from the
# finished checkpoint that gives the same files, and the refusal of bad flags.
# Usage: database_cli_test.sh ROLLSIM_BINARY SCRATCH_DIRECTORY
set -euo pipefail
source "$(dirname "$0")/cli_common.sh" database "$@"
rm -rf "$dir/out" "$dir/stdout" "$dir/stderr" "$dir/case.json" "$dir/points.csv"

# 1. Two roll angles, three deflections, a short damping run: 12 points and the damping.
cat >"$dir/case.json" <<'JSON'
{"name": "tiny database", "steady": {"max_cycles": 30},
 "time": {"dtau": 1.0, "inner_max_cycles": 3},
 "database": {"phi_min_deg": -5, "phi_max_deg": 5, "damping_reduced_frequency": 0.5,
              "damping_periods": 2}}
JSON
run() {
  "$rollsim" database "$dir/case.json" --grid tiny --phi-step 10 --deltas -5,0,5 --out "$dir/out" \
    "$@" >"$dir/stdout" 2>"$dir/stderr" || { cat "$dir/stderr" >&2; fail "rollsim database $* exited with $?"; }
}
run
[ "$(grep -c "^item " "$dir/stdout")" -eq 13 ] || fail "not one progress line per item"
grep -q "^item  13/13  damping" "$dir/stdout" || fail "no damping line"
tail -n 1 "$dir/stdout" | python3 -c '
import json, math, sys
r = json.loads(sys.stdin.read())
for key in ["points", "clp", "clp_free_decay", "wall_s", "phi_deg", "cl_up", "cl_down",
            "hysteresis", "equilibria"]:
    assert key in r, "missing key " + key
# Between -5 and 5 deg the restoring C_l crosses 0 at delta 0: one stable zero per branch.
zero = [e for e in r["equilibria"]["0"] if e["branch"] == "outward"]
assert len(zero) == 1 and zero[0]["stable"] and abs(zero[0]["phi_deg"]) < 1, r["equilibria"]
assert r["points"] == 12, r["points"]
assert r["phi_deg"] == [-5, 5], r["phi_deg"]
assert r["clp"] < 0.0, "no roll damping: %g" % r["clp"]
assert r["cl_up"][1] < 0.0 < r["cl_down"][0], "a rolled wing rolls back"
' || fail "result line is wrong: $(tail -n 1 "$dir/stdout")"
for f in database.h5 points.csv table.json checkpoint.h5; do
  [ -s "$dir/out/$f" ] || fail "missing $dir/out/$f"
done
[ "$(wc -l <"$dir/out/points.csv")" -eq 13 ] || fail "points.csv lacks rows"

# 2. The files for h5py and json alone: the table is the points' C_l at delta 0.
/usr/bin/python3 - "$dir/out" <<'PY' || fail "database.h5 or table.json content"
import csv, json, sys
import h5py, numpy as np
out = sys.argv[1]
table = json.load(open(out + "/table.json"))
assert sorted(table) == ["alpha_deg", "clp", "down", "mach", "phi_deg", "up"], sorted(table)
rows = list(csv.DictReader(open(out + "/points.csv")))
with h5py.File(out + "/database.h5", "r") as f:
    assert f.attrs["kind"] == "aero-database"
    assert json.loads(f.attrs["case"])["database"]["delta_deg"] == [-5, 0, 5]
    assert f.attrs["clp"] == table["clp"]
    p = f["points"]
    assert p["Cl"].shape == (12,)
    up = p["up"][...] == 1
    neutral = p["delta_deg"][...] == 0
    for sweep, mask in (("up", up), ("down", ~up)):
        sel = mask & neutral
        order = np.argsort(p["phi_deg"][sel])
        assert list(p["Cl"][sel][order]) == table[sweep]["cl"], sweep
        assert list(f["table/" + sweep + "/cl"][...]) == table[sweep]["cl"], sweep
    assert np.all(np.isnan(p["breakdown_port_x"][...]) | (p["breakdown_port_x"][...] > 0))
    assert [float(r["Cl"]) for r in rows] == list(p["Cl"][...])
    # Every criterion of both sides, in points.csv and database.h5 alike; the primary columns
    # are the reversed-flow criterion.
    for side in ("port", "starboard"):
        assert [r["breakdown_%s_x" % side] for r in rows] == \
            [r["%s_reversed_flow_x" % side] for r in rows], side
        for c in ("deceleration_x", "total_pressure_x", "helicity_x"):
            stored = p["breakdown_%s_%s" % (side, c)][...]
            assert stored.shape == (12,), (side, c)
            csv_x = np.array([float(r["%s_%s" % (side, c)] or "nan") for r in rows])
            assert np.array_equal(csv_x, stored, equal_nan=True), (side, c)
PY

# 3. Resuming the finished build computes nothing and writes the same files; a second build
#    into the same directory is refused.
cp "$dir/out/points.csv" "$dir/points.csv"
run --resume
grep -q "resuming after item 13/13" "$dir/stdout" || fail "did not resume: $(head -n 3 "$dir/stdout")"
cmp -s "$dir/points.csv" "$dir/out/points.csv" || fail "the resumed points.csv differs"
if "$rollsim" database "$dir/case.json" --out "$dir/out" >"$dir/stdout" 2>"$dir/stderr"; then
  fail "a second build into the same directory was accepted"
fi
grep -q "resume" "$dir/stderr" || fail "the refusal does not say --resume: $(cat "$dir/stderr")"

# 4. Bad values are refused before any work, naming the flag or the case path.
if "$rollsim" database --grid tiny --deltas -5,5 --out "$dir/bad" >"$dir/stdout" 2>"$dir/stderr"; then
  fail "deltas without 0 were accepted"
fi
grep -q "database.delta_deg" "$dir/stderr" || fail "error does not name the path: $(cat "$dir/stderr")"
if "$rollsim" database --grid tiny --deltas 0,x --out "$dir/bad" >"$dir/stdout" 2>"$dir/stderr"; then
  fail "a delta that is not a number was accepted"
fi
grep -q -- "--deltas" "$dir/stderr" || fail "error does not name the flag: $(cat "$dir/stderr")"
echo "database cli: ok"
