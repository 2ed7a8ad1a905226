#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# scripts/solution_from_checkpoint.py on the tiny grid: a converged steady point at phi 6 flown in
# time at that fixed phi barely moves, so its checkpoint, turned back into a solution file, must
# be the steady solution again (momentum in body axes, not in the wind frame of phi 6) on the same
# nodes; a file that is not a checkpoint is refused by name.
# Usage: solution_from_checkpoint_cli_test.sh ROLLSIM SCRATCH
set -euo pipefail
source "$(dirname "$0")/cli_common.sh" solution_from_checkpoint "$@"
rm -rf "$dir"/*
cat >"$dir/case.json" <<'JSON'
{"name": "tiny checkpoint to solution", "grid": {"preset": "tiny"},
 "steady": {"max_cycles": 300, "residual_drop": 8.0},
 "time": {"dtau": 0.5, "inner_max_cycles": 30, "inner_residual_drop": 3.0}}
JSON
script="$(dirname "$0")/../../scripts/solution_from_checkpoint.py"
"$rollsim" steady "$dir/case.json" --phi 6 --out "$dir/steady" >/dev/null || fail "steady"
"$rollsim" run "$dir/case.json" --dir "$dir/fixed" --set motion.coupling=fixed \
  --set motion.phi0_deg=6 --set schedule.preset=none --set steady.max_cycles=1 \
  --set steady.restart="$dir/steady/solution.h5" --set time.tau_end=1 \
  --set output.checkpoint_every=1 --set "output.snapshot_tau=[]" >/dev/null || fail "run"
checkpoint=$(ls "$dir"/fixed/checkpoints/step-*.h5 | tail -n 1)
/usr/bin/python3 "$script" --rollsim "$rollsim" "$checkpoint" --out "$dir/from_checkpoint.h5" \
  >/dev/null || fail "the conversion failed"
if /usr/bin/python3 "$script" --rollsim "$rollsim" "$dir/steady/solution.h5" --out "$dir/x.h5" \
  2>"$dir/refused.txt"; then
  fail "a solution file was taken for a checkpoint"
fi
grep -q "not a rollsim checkpoint" "$dir/refused.txt" || fail "the refusal: $(cat "$dir/refused.txt")"
/usr/bin/python3 - "$dir" <<'PY' || fail "the converted solution"
import sys
import h5py
import numpy as np
d = sys.argv[1]
with h5py.File(f"{d}/steady/solution.h5", "r") as a, h5py.File(f"{d}/from_checkpoint.h5", "r") as b:
    assert b.attrs["kind"] == "rollsim steady solution", dict(b.attrs)
    for n in "xyz":
        assert np.array_equal(a[f"/grid/{n}"][...], b[f"/grid/{n}"][...]), n
    ua, ub = a["/solution/U"][...], b["/solution/U"][...]
    assert ua.shape == ub.shape, (ua.shape, ub.shape)
    # Two steps from a converged state: the flow moved to the inner convergence only, while a
    # momentum left in the wind frame would differ by sin(6 deg) of the free stream's.
    moved = np.abs(ua - ub).max()
    assert moved < 1e-5, moved
    assert np.abs(ua[..., 2:4]).max() > 0.05, "the case has no cross-flow momentum to test"
PY
"$rollsim" run "$dir/case.json" --dir "$dir/restarted" --set motion.coupling=fixed \
  --set motion.phi0_deg=6 --set schedule.preset=none --set steady.max_cycles=1 \
  --set steady.restart="$dir/from_checkpoint.h5" --set time.tau_end=0.5 \
  --set "output.snapshot_tau=[]" >/dev/null || fail "a run from the converted solution"
echo "solution_from_checkpoint cli: ok"
