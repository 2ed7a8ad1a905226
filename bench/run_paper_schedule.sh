#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Whole-run figures of the coupled solver: the paper schedule to tau = 400 of each case
# studies/cases/CASE.json (coarse, medium, paper, paper-lu-sgs), with the wall time, the time to
# the first checkpoint, the checkpoint share, the inner cycles and cost per step, and the roll
# history's landmarks (phi at tau = 160, 290, 390, the peak after the first ramp, the end), as a
# markdown table, and a plot of all histories. Usage: bench/run_paper_schedule.sh [CASE ...]
# (default: coarse medium); OMP_NUM_THREADS sets the threads; SET="path=value ..." changes the
# cases (e.g. SET=numerics.smoother=lu-sgs); results go to out/bench/run/.
set -euo pipefail
# shellcheck source=bench/bench_common.sh
source "$(dirname "$0")/bench_common.sh"
bench_setup out/bench/run coarse medium -- "$@"

echo "| case | wall [s] | first checkpoint [s] | checkpoint share | inner cycles per step (steps at the limit) | us per cell per step | phi(160) | phi(290) | phi(390) | peak after first ramp | final phi, C_l |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
overrides=()
for setting in ${SET:-}; do overrides+=(--set "$setting"); done
plots=()
for case_name in "${presets[@]}"; do
  dir="$out/$case_name"
  rm -rf "$dir"
  "$rollsim" run "studies/cases/$case_name.json" --dir "$dir" "${overrides[@]}" >"$dir.log"
  plots+=("$dir=$case_name")
  tail -n 1 "$dir.log" | /usr/bin/python3 -c '
import csv, json, sys
s = json.loads(sys.stdin.read())
rows = list(csv.DictReader(open(sys.argv[1] + "/history.csv")))
tau = [float(r["tau"]) for r in rows]
phi = [float(r["phi_deg"]) for r in rows]
def at(t):
    return phi[min(range(len(tau)), key=lambda n: abs(tau[n] - t))]
ramp = [n for n in range(len(tau)) if 26.9 <= tau[n] <= 157.0]
peak = max(ramp, key=lambda n: phi[n])
print("| %s | %.0f | %.1f | %.2f %% | %.1f (%d) | %.1f | %+.2f | %+.2f | %+.2f | %+.2f at tau %.1f | %+.2f, %+.5f |" % (
    sys.argv[2], s["wall_s"], s["first_checkpoint_s"], 100 * s["checkpoint_share"],
    s["inner_cycles_per_step"], s["steps_at_inner_max_cycles"], s["us_per_cell_step"], at(160), at(290), at(390),
    phi[peak], tau[peak], s["phi_deg"], s["Cl"]))
' "$dir" "$case_name"
done
/usr/bin/python3 scripts/plot_history.py "$out/roll_history.png" "${plots[@]}" >/dev/null
echo
echo "plot: $out/roll_history.png"
