#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Instructions per cell per W cycle, the machine-independent measure of the steady solver's
# cost: `rollsim steady` from the free stream under callgrind, counting only inside
# rollsim::time::Multigrid::cycle() (--toggle-collect), divided by the cycles and the grid's
# cells. Usage: bench/callgrind_per_cell.sh [PRESET [SCHEME [SMOOTHER [CYCLES]]]]
# (default: paper jst lu-sgs 4); one thread. Valgrind shows the program a processor without
# AVX-512, so a run-time choice of kernels counts the AVX2 ones. Prints one line of JSON;
# the callgrind file and the run's log go to out/bench/callgrind/.
set -euo pipefail
cd "$(dirname "$0")/.."
rollsim=${ROLLSIM:-build/bin/rollsim}
[ -x "$rollsim" ] || { echo "build first: cmake --build build" >&2; exit 2; }
command -v valgrind >/dev/null || { echo "valgrind is not installed (scripts/setup)" >&2; exit 2; }
preset=${1:-paper}
scheme=${2:-jst}
smoother=${3:-lu-sgs}
cycles=${4:-4}
out=${OUT:-out/bench/callgrind}
mkdir -p "$out"
name="$out/${preset}_${scheme}_${smoother}_$cycles"

OMP_NUM_THREADS=1 valgrind --tool=callgrind --callgrind-out-file="$name.callgrind" \
  --toggle-collect='rollsim::time::Multigrid::cycle()' \
  "$rollsim" steady --preset "$preset" --cycles "$cycles" --set numerics.scheme="$scheme" \
  --set numerics.smoother="$smoother" >"$name.log" 2>"$name.valgrind.log"

# The last line of the log is the steady result (grid points, cycles run); the callgrind file's
# "totals:" line the instructions collected inside cycle().
/usr/bin/python3 - "$name" "$preset" "$scheme" "$smoother" <<'EOF'
import json, sys
name, preset, scheme, smoother = sys.argv[1:5]
with open(name + ".log") as f:
    result = json.loads(f.read().splitlines()[-1])
ni, nj, nk = result["grid"]
cells = (ni - 1) * (nj - 1) * (nk - 1)
cycles = result["cycles"]
totals = [line for line in open(name + ".callgrind") if line.startswith("totals:")]
if not totals:
    sys.exit(name + ".callgrind: no totals line")
instructions = int(totals[0].split()[1])
if instructions == 0:
    sys.exit("no instruction counted inside rollsim::time::Multigrid::cycle(): was it renamed?")
print(json.dumps({"preset": preset, "scheme": scheme, "smoother": smoother, "cells": cells,
                  "cycles": cycles, "instructions": instructions,
                  "instructions_per_cell_per_cycle": round(instructions / (cells * cycles))}))
EOF
