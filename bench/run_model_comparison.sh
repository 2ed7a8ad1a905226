#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The level-2 model against the coupled CFD (testcase.md 8) for each preset: the aerodynamic
# database (studies/database-coarse.json's case on that grid: steady sweeps up and down, C_lp),
# then the paper schedule to tau = 400 with level 2, level 2 with hysteresis and level 3
# (studies/cases/PRESET.json), their landmarks as a markdown table and two plots: the
# database's C_l(phi) and the three histories overlaid. A database or level-3 run already in
# out/bench/ is reused. Usage: bench/run_model_comparison.sh [PRESET ...] (default: coarse);
# OMP_NUM_THREADS sets the threads; results go to out/bench/models/.
set -euo pipefail
# shellcheck source=bench/bench_common.sh
source "$(dirname "$0")/bench_common.sh"
bench_setup out/bench/models coarse -- "$@"

echo "| grid | engine | phi(67.5) | phi(160) | phi(290) | phi(320) | phi(390) | final phi | wall [s] |"
echo "|---|---|---|---|---|---|---|---|---|"
for preset in "${presets[@]}"; do
  database="out/bench/database/$preset"
  if [ ! -f "$database/table.json" ]; then
    mkdir -p out/bench/database
    /usr/bin/python3 - "$preset" "out/bench/database/$preset-case.json" <<'PY'
import json, sys
case = json.load(open("studies/database-coarse.json"))["case"]
case["grid"]["preset"] = sys.argv[1]
case["name"] = "database, %s grid" % sys.argv[1]
json.dump(case, open(sys.argv[2], "w"), indent=1)
PY
    "$rollsim" database "out/bench/database/$preset-case.json" --out "$database" >"$database.log"
  fi
  /usr/bin/python3 scripts/plot_database.py "$out/database_$preset.png" "$database=$preset"
  plots=()
  for engine in level3 level2 level2-hysteresis; do
    dir="$out/$preset-$engine"
    if [ "$engine" = level3 ] && [ -f "out/bench/run/$preset/history.csv" ]; then
      dir="out/bench/run/$preset"
      wall=$(tail -n 1 "out/bench/run/$preset.log" | /usr/bin/python3 -c \
        'import json, sys; print("%.0f" % json.loads(sys.stdin.read())["wall_s"])')
    else
      rm -rf "$dir"
      /usr/bin/python3 - "$preset" "$engine" "$database/table.json" "$dir.json" <<'PY'
import json, sys
case = json.load(open("studies/cases/%s.json" % sys.argv[1]))
case["model"] = {"engine": sys.argv[2], "table": json.load(open(sys.argv[3]))}
case["name"] = "%s, %s" % (case["name"], sys.argv[2])
json.dump(case, open(sys.argv[4], "w"), indent=1)
PY
      "$rollsim" run "$dir.json" --dir "$dir" >"$dir.log"
      wall=$(tail -n 1 "$dir.log" | /usr/bin/python3 -c \
        'import json, sys; print("%.2f" % json.loads(sys.stdin.read())["wall_s"])')
    fi
    plots+=("$dir=$engine")
    /usr/bin/python3 - "$dir/history.csv" "$preset" "$engine" "$wall" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
tau = [float(r["tau"]) for r in rows]
phi = [float(r["phi_deg"]) for r in rows]
def at(t):
    return "%+.2f" % phi[min(range(len(tau)), key=lambda n: abs(tau[n] - t))]
print("| %s | %s | %s | %s | %s | %s | %s | %+.2f | %s |" % (
    sys.argv[2], sys.argv[3], at(67.5), at(160), at(290), at(320), at(390), phi[-1], sys.argv[4]))
PY
  done
  /usr/bin/python3 scripts/plot_history.py "$out/histories_$preset.png" "${plots[@]}" >/dev/null
done
echo
echo "plots: $out/database_*.png, $out/histories_*.png"
