#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# scripts/continuation.py on the tiny grid: the up and down sweeps in order, each restarted point
# settled first, points.csv with the four breakdown criteria per side, a second call that solves
# nothing again, and a mirror-symmetric loop; with --unsteady-tau, the points that reach no steady
# state flown in time at their fixed phi, their statistics in points.csv. Usage: continuation_cli_test.sh ROLLSIM SCRATCH
set -euo pipefail
source "$(dirname "$0")/cli_common.sh" continuation "$@"
out="$dir/loop"
rm -rf "$out" "$dir/case.json" "$dir/first" "$dir/second" "$dir/stalled" "$dir/stalled.json"
cat >"$dir/case.json" <<'JSON'
{"name": "tiny continuation", "grid": {"preset": "tiny"},
 "steady": {"max_cycles": 60, "residual_drop": 4.0, "drop_from": "free-stream"}}
JSON
script="$(dirname "$0")/../../scripts/continuation.py"
run() {
  /usr/bin/python3 "$script" --rollsim "$rollsim" --case "$dir/case.json" --out "$out" \
    --phi-min 0 --phi-max 4 --step 2 --down-to -2 --min-cycles 5
}
run >"$dir/first" || fail "the continuation failed: $(cat "$dir/first")"
[ "$(grep -c '^point ' "$dir/first")" -eq 6 ] || fail "not six points: $(cat "$dir/first")"
[ ! -e "$out/up_+0.00/settle" ] || fail "the first point, from the free stream, was settled"
for p in up_+2.00 up_+4.00 down_+2.00 down_+0.00 down_-2.00; do
  [ -s "$out/$p/settle/solution.h5" ] || fail "$p was not settled first"
  grep -q "restarting from $out/$p/settle/solution.h5" "$out/$p/log.txt" ||
    fail "$p did not restart from its settled state"
done
grep -q "restarting from $out/up_+0.00/solution.h5" "$out/up_+2.00/settle/log.txt" ||
  fail "up 2 did not start from its neighbour"
grep -q "restarting from $out/up_+4.00/solution.h5" "$out/down_+2.00/settle/log.txt" ||
  fail "the down sweep did not start from the end of the up sweep"
stamp=$(stat -c %Y "$out/down_-2.00/solution.h5")
run >"$dir/second" || fail "the second call failed"
cmp -s <(cut -d' ' -f1-12 "$dir/first") <(cut -d' ' -f1-12 "$dir/second") ||
  fail "the second call reports other points"
[ "$(stat -c %Y "$out/down_-2.00/solution.h5")" = "$stamp" ] || fail "a finished point ran again"
/usr/bin/python3 - "$out/points.csv" <<'PY' || fail "points.csv"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert [(r["sweep"], float(r["phi_deg"])) for r in rows] == [
    ("up", 0), ("up", 2), ("up", 4), ("down", 2), ("down", 0), ("down", -2)], rows
for side in ("port", "starboard"):
    for c in ("reversed_flow_x", "deceleration_x", "total_pressure_x", "helicity_x"):
        assert f"{side}_{c}" in rows[0], (side, c)
by = {(r["sweep"], float(r["phi_deg"])): r for r in rows}
for r in rows:
    assert r["converged"] == "1", r
    assert int(r["cycles"]) >= (1 if r is rows[0] else 5), r
# Without a burst the branches agree and the loop is mirror symmetric, to the 4 orders of
# convergence (about 1 % of C_l here).
up2, down2, down_m2 = by[("up", 2)], by[("down", 2)], by[("down", -2)]
scale = abs(float(up2["Cl"]))
assert scale > 1e-5, up2
assert abs(float(up2["Cl"]) - float(down2["Cl"])) < 0.03 * scale, (up2, down2)
assert abs(float(up2["Cl"]) + float(down_m2["Cl"])) < 0.03 * scale, (up2, down_m2)
PY

# A cycle limit far below the residual drop: no point converges, so each is flown in time.
cat >"$dir/stalled.json" <<'JSON'
{"name": "tiny stalled", "grid": {"preset": "tiny"},
 "steady": {"max_cycles": 6, "residual_drop": 8.0},
 "time": {"dtau": 0.5, "inner_max_cycles": 30, "inner_residual_drop": 2.0}}
JSON
/usr/bin/python3 "$script" --rollsim "$rollsim" --case "$dir/stalled.json" --out "$dir/stalled" \
  --phi-min 0 --phi-max 2 --step 2 --no-down --min-cycles 0 --unsteady-tau 2 >"$dir/third" ||
  fail "the continuation with --unsteady-tau failed: $(cat "$dir/third")"
grep -q "in time to tau 2: Cl" "$dir/third" || fail "no point reported in time: $(cat "$dir/third")"
/usr/bin/python3 - "$dir/stalled" <<'PY' || fail "points.csv of the points flown in time"
import csv, sys
out = sys.argv[1]
rows = list(csv.DictReader(open(f"{out}/points.csv")))
assert len(rows) == 2, rows
for r in rows:
    assert r["converged"] == "0", r
    assert float(r["time_tau"]) == 2.0, r
    history = list(csv.DictReader(open(f"{out}/up_{float(r['phi_deg']):+.2f}/fixed/history.csv")))
    assert len(history) == 5 and float(history[-1]["tau"]) == 2.0, history
    late = [float(h["Cl"]) for h in history if float(h["tau"]) >= 0.5]
    assert float(r["Cl_time_min"]) == min(late) and float(r["Cl_time_max"]) == max(late), (r, late)
    assert float(r["Cl_time_min"]) <= float(r["Cl_time_mean"]) <= float(r["Cl_time_max"]), r
PY
echo "continuation cli: ok"
