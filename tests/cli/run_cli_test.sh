#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# `rollsim run` end to end on the tiny grid: a straight run and its files, then runs stopped by
# SIGTERM, killed by SIGKILL at arbitrary moments (checkpoint writes among them), resumed from a
# damaged newest checkpoint and extended past their first tau_end, each of which must end with
# the straight run's history byte for byte, its final state bit for bit and its snapshots, the
# volume time series listing each once (also when a resume writes one again); the refusals of
# another case, of a directory that holds checkpoints and of a bad value; the restart equality
# for the transfer-matrix and bdf2 couplings. Checked with python3's json and xml modules and
# h5py.
# Usage: run_cli_test.sh ROLLSIM_BINARY SCRATCH_DIRECTORY
set -euo pipefail
# shellcheck source-path=SCRIPTDIR source=cli_common.sh
source "$(dirname "$0")/cli_common.sh" run "$@"
rm -rf "${dir:?}"/*
py=/usr/bin/python3

# 60 steps of dtau 0.5 (about 20 ms each on one thread): long enough to stop part way, short
# enough for the whole script to take 15 to 30 s.
cat >"$dir/case.json" <<'JSON'
{"name": "cli run", "grid": {"preset": "tiny"}, "steady": {"max_cycles": 40},
 "time": {"dtau": 0.5, "tau_end": 30, "inner_max_cycles": 4},
 "schedule": {"preset": "custom", "segments": [
   {"type": "ramp", "tau_start": 0, "tau_end": 3, "delta_start_deg": 0, "delta_end_deg": 5},
   {"type": "hold", "tau_start": 3, "tau_end": 100, "delta_start_deg": 5}]},
 "output": {"checkpoint_every": 2, "snapshot_tau": [4, 20]}}
JSON
steps=60
header="tau,phi_deg,dphi_dtau,Cl,delta_deg,CL,CD,Cn,inner_cycles,inner_residual,breakdown_port_x,\
breakdown_starboard_x"

# run NAME ARGS...: rollsim run with the case file, stdout and stderr to $dir/NAME.out and
# $dir/NAME.err; sets rc to its exit code.
run() {
  local name=$1
  shift
  rc=0
  "$rollsim" run "$dir/case.json" "$@" >"$dir/$name.out" 2>"$dir/$name.err" || rc=$?
}

# expect_rc NAME CODE: the run NAME exited with CODE, else its stderr and a failure.
expect_rc() {
  if [ "$rc" -ne "$2" ]; then
    tail -n 20 "$dir/$1.err" >&2
    fail "$1: rollsim run exited with $rc, expected $2"
  fi
}

# rows FILE: the lines of a file so far, 0 if it does not exist yet.
rows() {
  if [ -f "$1" ]; then wc -l <"$1"; else echo 0; fi
}

# stop_part_way NAME LINES DIR ARGS...: starts a run into DIR in the background, waits until its
# history.csv has LINES lines (the header, step 0 and then one per step: the stepping loop, with
# its signal handler, is running), sends SIGTERM and expects exit code 143 and an unfinished
# summary.
stop_part_way() {
  local name=$1 lines=$2 run_dir=$3 pid waited=0
  shift 3
  "$rollsim" run "$dir/case.json" --dir "$run_dir" "$@" >"$dir/$name.out" 2>"$dir/$name.err" &
  pid=$!
  while [ "$(rows "$run_dir/history.csv")" -lt "$lines" ]; do
    if ! kill -0 "$pid" 2>/dev/null; then
      rc=0
      wait "$pid" || rc=$?
      tail -n 20 "$dir/$name.err" >&2
      fail "$name: the run ended (exit $rc) before history.csv had $lines lines"
    fi
    waited=$((waited + 1))
    [ "$waited" -le 3000 ] || { kill -KILL "$pid"; fail "$name: no $lines lines in 30 s"; }
    sleep 0.01
  done
  kill -TERM "$pid"
  rc=0
  wait "$pid" || rc=$?
  expect_rc "$name" 143
  summary_is "$name" 'not s["finished"] and s["resumed_from_step"] is None and 0 < s["steps"] < '"$steps"
}

# summary_is NAME PYTHON_EXPRESSION: the last stdout line of run NAME is a JSON object s for
# which the expression holds.
summary_is() {
  tail -n 1 "$dir/$1.out" | "$py" -c '
import json, sys
s = json.loads(sys.stdin.read())
sys.exit(0 if eval(sys.argv[1]) else 1)' "$2" ||
    fail "$1: summary fails ($2): $(tail -n 1 "$dir/$1.out")"
}

# summary_value NAME KEY
summary_value() {
  tail -n 1 "$dir/$1.out" | "$py" -c 'import json, sys; print(json.loads(sys.stdin.read())[sys.argv[1]])' "$2"
}

# newest_checkpoint DIR: the path of the highest step's checkpoint.
newest_checkpoint() {
  find "$1/checkpoints" -maxdepth 1 -name 'step-*.h5' | sort | tail -n 1
}

# checkpoint_count DIR
checkpoint_count() {
  find "$1/checkpoints" -maxdepth 1 -name 'step-*.h5' | wc -l
}

# same_state NAME CHECKPOINT REFERENCE: the two checkpoints hold the same step, tau, fingerprint
# and, bit for bit, the same /flow, /roll, /grid and /history datasets.
same_state() {
  "$py" - "$2" "$3" <<'PY' || fail "$1: the final checkpoint $2 differs from $3"
import sys
import h5py, numpy as np

def datasets(f):
    out = {}
    f.visititems(lambda name, o: out.__setitem__(name, o[...]) if isinstance(o, h5py.Dataset) else None)
    return out

with h5py.File(sys.argv[1], "r") as a, h5py.File(sys.argv[2], "r") as b:
    for key in ["step", "tau", "fingerprint", "layout_version"]:
        assert a.attrs[key] == b.attrs[key], (key, a.attrs[key], b.attrs[key])
    da, db = datasets(a), datasets(b)
    assert sorted(da) == sorted(db), (sorted(da), sorted(db))
    for group in ["flow/U", "flow/U_prev", "roll/", "grid/", "history/"]:
        assert any(name.startswith(group) for name in da), "no " + group
    for name in da:
        x, y = da[name], db[name]
        # The raw bits: NaN (no breakdown) equals NaN, -0.0 differs from 0.0.
        assert x.dtype == y.dtype and x.shape == y.shape, (name, x.dtype, y.dtype, x.shape, y.shape)
        assert x.tobytes() == y.tobytes(), name + " differs"
        if x.dtype.kind == "f":
            assert np.array_equal(x, y, equal_nan=True), name
    assert da["flow/U"].size > 0 and da["flow/U_prev"].shape == da["flow/U"].shape
PY
}

# snapshots_listed NAME DIR: the time series snapshots/solution.pvd lists the volume snapshots
# at tau 4 and 20, once each, and a reader without VTK reads them.
snapshots_listed() {
  "$py" - "$2/snapshots" "$(dirname "$0")/../../scripts" <<'PY' || fail "$1: the snapshots in $2/snapshots"
import os, sys
sys.path.insert(0, sys.argv[2])
from vtk_xml import read_pvd, read_vts
entries = read_pvd(os.path.join(sys.argv[1], "solution.pvd"))
assert entries == [(4.0, "solution_tau_0004.000.vts"), (20.0, "solution_tau_0020.000.vts")], entries
for _, name in entries:
    assert read_vts(os.path.join(sys.argv[1], name))["dims"] == (10, 17, 7)
PY
}

# snapshot_files DIR: the files in DIR/snapshots, without the temporary files of writes that a
# SIGKILL interrupted.
snapshot_files() {
  find "$1/snapshots" -maxdepth 1 -type f ! -name '*.tmp.*' -printf '%f\n' | sort
}

# same_snapshots NAME DIR REFERENCE_DIR: listed as above, and the same snapshot files as the
# reference's, byte for byte.
same_snapshots() {
  snapshots_listed "$1" "$2"
  [ "$(snapshot_files "$2")" = "$(snapshot_files "$3")" ] ||
    fail "$1: snapshots $(snapshot_files "$2" | tr '\n' ' '), expected $(snapshot_files "$3" | tr '\n' ' ')"
  for f in $(snapshot_files "$3"); do
    cmp "$3/snapshots/$f" "$2/snapshots/$f" >&2 || fail "$1: $f differs"
  done
}

# same_history NAME DIR REFERENCE_DIR: history.csv byte for byte.
same_history() {
  cmp "$2/history.csv" "$3/history.csv" >&2 ||
    fail "$1: $2/history.csv differs from the straight run's $3/history.csv"
}

# 1. The straight run A to tau_end.
run a --dir "$dir/a"
expect_rc a 0
summary_is a 's["finished"] is True and s["resumed_from_step"] is None and s["steps"] == '"$steps"' and s["tau"] == 30'
summary_is a 'all(k in s for k in ["steps", "tau", "phi_deg", "wall_s", "checkpoints", "resumed_from_step", "finished", "checkpoint_s", "first_checkpoint_s"])'
# The steady start, every second step; no step is the last one twice.
summary_is a 's["checkpoints"] == 1 + '"$steps"' // 2 and 0 < s["checkpoint_s"] < s["wall_s"] and 0 < s["first_checkpoint_s"] < s["wall_s"]'
summary_is a 'abs(s["phi_deg"]) > 1 and s["phi_deg"] == s["phi_deg"] and s["run_fingerprint"]'
grep -q "^step " "$dir/a.out" || fail "a: no progress lines"
[ "$(head -n 1 "$dir/a/history.csv")" = "$header" ] ||
  fail "a: history.csv header is '$(head -n 1 "$dir/a/history.csv")'"
[ "$(rows "$dir/a/history.csv")" -eq $((steps + 2)) ] ||
  fail "a: history.csv has $(rows "$dir/a/history.csv") lines, expected the header and $((steps + 1)) rows"
[ -s "$dir/a/history.h5" ] || fail "a: no history.h5"
[ -s "$dir/a/snapshots/surface_cp_tau_0004.000.vtk" ] ||
  fail "a: no snapshot at tau 4: $(ls "$dir/a/snapshots" 2>&1)"
snapshots_listed a "$dir/a"
[ "$(checkpoint_count "$dir/a")" -eq 2 ] ||
  fail "a: expected two checkpoints, found: $(ls "$dir/a/checkpoints")"
final=$(printf 'step-%08d.h5' "$steps")
[ -f "$dir/a/checkpoints/$final" ] || fail "a: no $final"
[ -f "$dir/a/checkpoints/$(printf 'step-%08d.h5' $((steps - 2)))" ] ||
  fail "a: the older generation is not step $((steps - 2)): $(ls "$dir/a/checkpoints")"
"$py" - "$dir/a/checkpoints/$final" "$dir/a/history.h5" "$dir/a/history.csv" "$steps" <<'PY' ||
import csv, json, math, re, sys
import h5py, numpy as np
steps = int(sys.argv[4])
with h5py.File(sys.argv[1], "r") as f:
    assert f.attrs["layout_version"] == 1, f.attrs["layout_version"]
    assert f.attrs["step"] == steps, f.attrs["step"]
    assert f.attrs["tau"] == 30.0, f.attrs["tau"]
    fp = f.attrs["fingerprint"]
    fp = fp.decode() if isinstance(fp, bytes) else fp
    assert re.fullmatch("[0-9a-f]{64}", fp), fp
    case = json.loads(f.attrs["case"])
    assert case["name"] == "cli run" and case["time"]["tau_end"] == 30, case
    u = f["flow/U"][...]
    assert u.shape == (6, 16, 9, 5), u.shape
    assert u.dtype == np.float64 and np.all(np.isfinite(u)) and np.all(u[..., 0] > 0)
    assert f["flow/U_prev"].shape == u.shape, f["flow/U_prev"].shape
    assert f["roll/has_prev"][0] == 1
    step = f["history/step"][...]
    assert np.array_equal(step, np.arange(steps + 1)), step
    phi_ckpt = f["history/phi_deg"][...]
with h5py.File(sys.argv[2], "r") as h:
    assert np.array_equal(h["history/phi_deg"][...], phi_ckpt)
with open(sys.argv[3]) as c:
    rows = list(csv.DictReader(c))
assert len(rows) == steps + 1
assert [float(r["phi_deg"]) for r in rows] == list(phi_ckpt)
assert float(rows[-1]["tau"]) == 30.0 and int(rows[1]["inner_cycles"]) <= 4
PY
  fail "a: checkpoint, history.h5 or history.csv content"
cp "$dir/a/history.csv" "$dir/a_history.csv"
# Four inner cycles are too few for tiny's steps: the summary counts the steps that used them all,
# as history.csv shows them, and stderr warns.
at_limit=$(awk -F, 'NR > 2 && $9 == 4' "$dir/a/history.csv" | wc -l)
[ "$at_limit" -gt 0 ] || fail "a: no step used all 4 inner cycles; the count is not exercised"
summary_is a 's["steps_at_inner_max_cycles"] == '"$at_limit"
grep -q "warning: $at_limit of $steps steps used all 4 inner cycles" "$dir/a.err" ||
  fail "a: no warning of the $at_limit steps at time.inner_max_cycles: $(cat "$dir/a.err")"

# 2. Run B of the same case, stopped by SIGTERM part way, then resumed to the end.
stop_part_way b_stop 12 "$dir/b"
b_step=$(summary_value b_stop steps)
[ "$(newest_checkpoint "$dir/b")" = "$dir/b/checkpoints/$(printf 'step-%08d.h5' "$b_step")" ] ||
  fail "b: the stop at step $b_step left no checkpoint of it: $(ls "$dir/b/checkpoints")"
[ "$(rows "$dir/b/history.csv")" -eq $((b_step + 2)) ] ||
  fail "b: history.csv of the stopped run does not end at step $b_step"
head -n $((b_step + 2)) "$dir/a/history.csv" | cmp - "$dir/b/history.csv" >&2 ||
  fail "b: the stopped run's history.csv is not the start of A's"
rm -rf "$dir/d"
cp -a "$dir/b" "$dir/d"  # for 4.
run b_resume --dir "$dir/b" --resume
expect_rc b_resume 0
summary_is b_resume 's["finished"] is True and s["resumed_from_step"] == '"$b_step"' and s["steps"] == '"$steps"
summary_is b_resume 's["steps_at_inner_max_cycles"] == '"$at_limit"  # the steps before the resume too
grep -q "resuming at step $b_step" "$dir/b_resume.out" || fail "b: no 'resuming at step $b_step'"
same_history b "$dir/b" "$dir/a"
same_state b "$dir/b/checkpoints/$final" "$dir/a/checkpoints/$final"
same_snapshots b "$dir/b" "$dir/a"  # tau 4 before the stop, 20 after
[ "$(checkpoint_count "$dir/b")" -eq 2 ] || fail "b: expected two checkpoints: $(ls "$dir/b/checkpoints")"

# 3. Run C: killed by SIGKILL at fixed moments after its start (in the steady start, in steps,
#    in checkpoint writes: every step writes one), resumed after each until a run ends by
#    itself. Whatever a kill hit, the end must be A's history; a temporary file of an
#    interrupted write must not count as a checkpoint.
resume=()
done_c=false
round=0
for pause in 0.15 0.35 0.25 0.05 0.3 0.2 0.45 0.1 0.4; do
  round=$((round + 1))
  "$rollsim" run "$dir/case.json" --dir "$dir/c" --set output.checkpoint_every=1 "${resume[@]}" \
    >"$dir/c_$round.out" 2>"$dir/c_$round.err" &
  pid=$!
  sleep "$pause"
  kill -KILL "$pid" 2>/dev/null || true
  rc=0
  { wait "$pid"; } 2>/dev/null || rc=$?
  case $rc in
    0) done_c=true && break ;;
    137) ;;
    *) tail -n 20 "$dir/c_$round.err" >&2 && fail "c: round $round exited with $rc, expected 0 or 137" ;;
  esac
  resume=(--resume)
done
if ! $done_c; then
  round=$((round + 1))
  run "c_$round" --dir "$dir/c" --set output.checkpoint_every=1 --resume
  expect_rc "c_$round" 0
fi
summary_is "c_$round" 's["finished"] is True and s["steps"] == '"$steps"
same_history "c (round $round)" "$dir/c" "$dir/a"
same_state c "$dir/c/checkpoints/$final" "$dir/a/checkpoints/$final"
same_snapshots c "$dir/c" "$dir/a"
[ "$(checkpoint_count "$dir/c")" -eq 2 ] ||
  fail "c: expected two checkpoints: $(ls "$dir/c/checkpoints")"
[ -s "$dir/c/history.h5" ] || fail "c: no history.h5"

# 4. A copy of the stopped B with its newest checkpoint damaged in the middle (inside
#    /flow/U_prev, which Fletcher32 guards): the resume falls back to the older generation with a
#    warning naming the damaged file, and still ends with A's history.
damaged=$(newest_checkpoint "$dir/d")
size=$(stat -c %s "$damaged")
dd if=/dev/zero of="$damaged" bs=1 seek=$((size / 2)) count=256 conv=notrunc status=none
# With the older generation damaged too, nothing is left to resume from: a refusal naming both
# files, and the directory as it was.
rm -rf "$dir/d2"
cp -a "$dir/d" "$dir/d2"
older=$(find "$dir/d2/checkpoints" -maxdepth 1 -name 'step-*.h5' | sort | head -n 1)
[ "$older" != "$dir/d2/checkpoints/$(basename "$damaged")" ] || fail "d2: only one checkpoint"
size=$(stat -c %s "$older")
dd if=/dev/zero of="$older" bs=1 seek=$((size / 2)) count=256 conv=notrunc status=none
run d2 --dir "$dir/d2" --resume
[ "$rc" -ne 0 ] || fail "d2: a resume with both checkpoints damaged was accepted"
if ! grep -q "$older" "$dir/d2.err" ||
  ! grep -q "$dir/d2/checkpoints/$(basename "$damaged")" "$dir/d2.err"; then
  fail "d2: the error does not name both damaged files: $(cat "$dir/d2.err")"
fi
cmp "$dir/d/history.csv" "$dir/d2/history.csv" >&2 || fail "d2: the refused resume changed history.csv"
run d --dir "$dir/d" --resume
expect_rc d 0
grep -q "warning.*$damaged" "$dir/d.err" ||
  fail "d: no warning naming $damaged on stderr: $(cat "$dir/d.err")"
summary_is d 's["finished"] is True and s["resumed_from_step"] is not None and 0 <= s["resumed_from_step"] < '"$b_step"
same_history d "$dir/d" "$dir/a"
same_state d "$dir/d/checkpoints/$final" "$dir/a/checkpoints/$final"
same_snapshots d "$dir/d" "$dir/a"
[ "$(checkpoint_count "$dir/d")" -eq 2 ] || fail "d: expected two checkpoints: $(ls "$dir/d/checkpoints")"

# 5. Refusals, each before any work and without touching the directory.
run other --dir "$dir/a" --resume --set numerics.dissipation.vis4=1.75
[ "$rc" -ne 0 ] || fail "other: a resume with another vis4 was accepted"
grep -q "another case" "$dir/other.err" || fail "other: no 'another case' in: $(cat "$dir/other.err")"
run again --dir "$dir/a"
[ "$rc" -ne 0 ] || fail "again: a run without --resume into a directory with checkpoints was accepted"
grep -q -- "--resume" "$dir/again.err" || fail "again: the error does not name --resume: $(cat "$dir/again.err")"
cmp "$dir/a/history.csv" "$dir/a_history.csv" >&2 || fail "refusals: A's history.csv changed"
if [ "$(checkpoint_count "$dir/a")" -ne 2 ] || [ ! -f "$dir/a/checkpoints/$final" ]; then
  fail "refusals: A's checkpoints changed: $(ls "$dir/a/checkpoints")"
fi
run bad --dir "$dir/bad" --set time.dtau=-1
[ "$rc" -ne 0 ] || fail "bad: dtau = -1 was accepted"
grep -q "time.dtau" "$dir/bad.err" || fail "bad: the error does not name time.dtau: $(cat "$dir/bad.err")"
[ -z "$(find "$dir/bad" -name '*.h5' 2>/dev/null)" ] || fail "bad: files written: $(find "$dir/bad")"
# A step count beyond the stated maximum (1,000,000) is refused before anything runs.
run endless --dir "$dir/endless" --set time.tau_end=100000 --set time.dtau=0.001
[ "$rc" -ne 0 ] || fail "endless: 1e8 physical steps were accepted"
grep -q "time.tau_end: .* physical steps" "$dir/endless.err" ||
  fail "endless: the error does not name time.tau_end: $(cat "$dir/endless.err")"
# A restart that is no solution is an input error naming the key and the file.
run unreadable --dir "$dir/unreadable" --set 'steady.restart="/etc/hostname"'
[ "$rc" -ne 0 ] || fail "unreadable: a restart from /etc/hostname was accepted"
grep -q "steady.restart: /etc/hostname: " "$dir/unreadable.err" ||
  fail "unreadable: the error does not name steady.restart: $(cat "$dir/unreadable.err")"
# A resume of a finished run with the same case does nothing and keeps its history.
run finished --dir "$dir/b" --resume
expect_rc finished 0
summary_is finished 's["finished"] is True and s["resumed_from_step"] == '"$steps"' and s["steps"] == '"$steps"
same_history finished "$dir/b" "$dir/a"

# 6. The restart equality for the other two couplings, on a shorter run (30 steps).
for coupling in transfer-matrix bdf2; do
  set_args=(--set "motion.coupling=\"$coupling\"" --set time.tau_end=15)
  run "${coupling}_straight" --dir "$dir/$coupling-straight" "${set_args[@]}"
  expect_rc "${coupling}_straight" 0
  stop_part_way "${coupling}_stop" 8 "$dir/$coupling" "${set_args[@]}"
  run "${coupling}_resume" --dir "$dir/$coupling" "${set_args[@]}" --resume
  expect_rc "${coupling}_resume" 0
  summary_is "${coupling}_resume" 's["finished"] is True and s["resumed_from_step"] > 0 and s["steps"] == 30'
  same_history "$coupling" "$dir/$coupling" "$dir/$coupling-straight"
  same_state "$coupling" "$dir/$coupling/checkpoints/step-00000030.h5" \
    "$dir/$coupling-straight/checkpoints/step-00000030.h5"
  "$py" - "$dir/$coupling/checkpoints/step-00000030.h5" "$coupling" <<'PY' ||
import json, sys
import h5py
with h5py.File(sys.argv[1], "r") as f:
    assert json.loads(f.attrs["case"])["motion"]["coupling"] == sys.argv[2]
PY
    fail "$coupling: the checkpoint's case does not have coupling $coupling"
  # The coupling changes the motion: the history is not the trapezoidal one.
  if head -n 32 "$dir/a/history.csv" | cmp -s - "$dir/$coupling/history.csv"; then
    fail "$coupling: the history equals the trapezoidal one"
  fi
done

# 7. tau_end is not part of the run's fingerprint: a finished run to tau 15, resumed with
#    tau_end 30, continues to A's end.
run e_half --dir "$dir/e" --set time.tau_end=15
expect_rc e_half 0
summary_is e_half 's["finished"] is True and s["steps"] == 30'
run e_rest --dir "$dir/e" --resume
expect_rc e_rest 0
summary_is e_rest 's["finished"] is True and s["resumed_from_step"] == 30 and s["steps"] == '"$steps"
same_history e "$dir/e" "$dir/a"
same_state e "$dir/e/checkpoints/$final" "$dir/a/checkpoints/$final"
same_snapshots e "$dir/e" "$dir/a"  # tau 4 in the run to 15, 20 in its continuation

# 8. A resume from a checkpoint before a snapshot writes that snapshot again: the time series
#    still lists it once.
run f_part --dir "$dir/f" --set time.tau_end=5 --set output.checkpoint_every=7
expect_rc f_part 0
rm "$dir/f/checkpoints/step-00000010.h5"
run f_rest --dir "$dir/f" --resume
expect_rc f_rest 0
summary_is f_rest 's["finished"] is True and s["resumed_from_step"] == 7 and s["steps"] == '"$steps"
same_history f "$dir/f" "$dir/a"
same_snapshots f "$dir/f" "$dir/a"

echo "run cli: ok"
