#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# bench/callgrind_per_cell.sh counts the instructions inside the W cycle of a tiny steady run:
# a count of zero (the function renamed, the toggle finding nothing) or a figure far from what
# a cycle costs fails.
set -euo pipefail
source "$(dirname "$0")/cli_common.sh" callgrind_per_cell "$@"
script="$(dirname "$0")/../../bench/callgrind_per_cell.sh"
line=$(ROLLSIM="$(realpath "$rollsim")" OUT="$(realpath "$dir")" "$script" tiny jst lu-sgs 2) ||
  fail "the script failed"
echo "$line"
/usr/bin/python3 - "$line" <<'PY' || fail "unexpected figures: $line"
import json, sys
r = json.loads(sys.argv[1])
assert r["cells"] == 864 and r["cycles"] == 2, r
per_cell = r["instructions_per_cell_per_cycle"]
# A JST LU-SGS W cycle costs thousands of instructions per cell on any grid (about 6,000 on
# medium); tiny's share of boundary faces makes it dearer, not a hundred times so.
assert 1000 < per_cell < 100000, per_cell
assert abs(r["instructions"] / (864 * 2) - per_cell) <= 0.5, r
PY
