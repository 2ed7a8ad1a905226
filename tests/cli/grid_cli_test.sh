#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# `rollsim grid` end to end, checked with tools that are not rollsim: python3's json module,
# h5dump and h5py. Usage: grid_cli_test.sh ROLLSIM_BINARY SCRATCH_DIRECTORY
set -euo pipefail
source "$(dirname "$0")/cli_common.sh" grid "$@"
# Only what this script writes is removed, so that a stale file cannot pass a check.
rm -f "$dir/g.h5" "$dir/g.xyz" "$dir/bad.h5" "$dir/stdout" "$dir/stderr" "$dir/h5dump.txt"
rm -f "$dir/vtk/grid_volume.vtk" "$dir/vtk/grid_surface.vtk"

# 1. A deflected tiny grid with every output; the last line of stdout is the JSON summary.
status=0
"$rollsim" grid --preset tiny --delta 5 --out "$dir/g.h5" --vtk "$dir/vtk" --plot3d "$dir/g.xyz" \
  >"$dir/stdout" 2>"$dir/stderr" || status=$?
if [ "$status" -ne 0 ]; then
  cat "$dir/stderr" >&2
  fail "rollsim grid --preset tiny exited with status $status"
fi
summary=$(tail -n 1 "$dir/stdout")
python3 - "$summary" <<'PY' || fail "JSON summary check failed: $summary"
import json
import numbers
import sys

s = json.loads(sys.argv[1])
assert isinstance(s, dict), "summary is not a JSON object"
for key in ["dims", "cells", "volume_min", "volume_max", "nonpositive_volumes", "skewness_max",
            "aspect_ratio_max", "wall_spacing_min", "degenerate_faces", "farfield_distance",
            "wall_s"]:
    assert key in s, "missing key " + key
for key in ["volume_min", "volume_max", "skewness_max", "aspect_ratio_max", "wall_spacing_min",
            "farfield_distance", "wall_s"]:
    assert isinstance(s[key], numbers.Real) and not isinstance(s[key], bool), key + " not a number"
assert s["dims"] == [10, 17, 7], "dims %r" % s["dims"]
assert s["cells"] == 864, "cells %r" % s["cells"]
assert s["nonpositive_volumes"] == 0, "nonpositive_volumes %r" % s["nonpositive_volumes"]
assert s["degenerate_faces"] == 96, "degenerate_faces %r" % s["degenerate_faces"]
assert s["farfield_distance"] >= 8 - 1e-9, "farfield_distance %r" % s["farfield_distance"]
assert 0 < s["volume_min"] <= s["volume_max"], "volumes %r %r" % (s["volume_min"], s["volume_max"])
assert 0 <= s["skewness_max"] <= 1, "skewness_max %r" % s["skewness_max"]
assert s["aspect_ratio_max"] >= 1, "aspect_ratio_max %r" % s["aspect_ratio_max"]
assert s["wall_spacing_min"] > 0, "wall_spacing_min %r" % s["wall_spacing_min"]
assert s["wall_s"] >= 0, "wall_s %r" % s["wall_s"]
PY

# 2. The HDF5 layout as h5dump sees it.
h5dump -H "$dir/g.h5" >"$dir/h5dump.txt" 2>&1 || fail "h5dump -H $dir/g.h5 failed"
grep -q 'GROUP "grid"' "$dir/h5dump.txt" || fail "h5dump shows no group \"grid\""
grep -q 'ATTRIBUTE "layout_version"' "$dir/h5dump.txt" ||
  fail "h5dump shows no attribute \"layout_version\""
for c in x y z; do
  grep -q "DATASET \"$c\"" "$dir/h5dump.txt" || fail "h5dump shows no dataset \"$c\""
  # And the dataset is in group grid.
  h5dump -H -d "/grid/$c" "$dir/g.h5" >/dev/null 2>&1 || fail "h5dump finds no dataset /grid/$c"
done

# 3. The file with h5py alone.
if ! /usr/bin/python3 -c 'import h5py' 2>/dev/null; then
  fail "python3-h5py is required: /usr/bin/python3 cannot import h5py (install the Debian" \
    "package python3-h5py; scripts/setup is the place that installs it)"
fi
/usr/bin/python3 - "$dir/g.h5" <<'PY' || fail "h5py check of $dir/g.h5 failed"
import sys

import h5py

with h5py.File(sys.argv[1], "r") as f:
    g = f["grid"]
    for c in "xyz":
        assert g[c].shape == (7, 17, 10), "grid/%s shape %r" % (c, g[c].shape)
    assert int(g.attrs["i_trailing_edge"]) == 6, "i_trailing_edge %r" % g.attrs["i_trailing_edge"]
    assert int(f.attrs["layout_version"]) == 1, "layout_version %r" % f.attrs["layout_version"]
    assert float(g.attrs["delta_deg"]) == 5.0, "delta_deg %r" % g.attrs["delta_deg"]
PY

# 4. The other outputs exist and are not empty.
for f in "$dir/vtk/grid_volume.vtk" "$dir/vtk/grid_surface.vtk" "$dir/g.xyz"; do
  [ -s "$f" ] || fail "$f is missing or empty"
done

# 5. Invalid input fails clearly and writes nothing.
status=0
"$rollsim" grid --dims 10,18,7 --out "$dir/bad.h5" >"$dir/stdout" 2>"$dir/stderr" || status=$?
[ "$status" -ne 0 ] || fail "rollsim grid --dims 10,18,7 exited with status 0"
grep -q "grid.nj" "$dir/stderr" || fail "stderr does not name grid.nj: $(cat "$dir/stderr")"
[ ! -e "$dir/bad.h5" ] || fail "$dir/bad.h5 was created for invalid input"

echo "grid cli: all checks passed"
