#!/usr/bin/env bash
# The welding scene (arc light, spatter, smoke, reflections, the realistic optics)
# through seamd --report in look-ahead mode: the crossings centre must keep the
# torch within the issue's bounds. Not in the TSan stage: there the pipeline runs
# 5-15x slower than the frame period, so the figure would be the sanitizer's, not
# the controller's (seamd.Weld covers the same threads under TSan).
set -euo pipefail
BIN="$1"; SRC="$2"
source "$(dirname "$0")/seamd_report_lib.sh"

report_config "$SRC/config/sim-welding.yaml" "$T/welding.yaml" -e "s#length_mm: 60#length_mm: 40#"
rc=0
"$BIN/seamd" --config "$T/welding.yaml" --report "$T/welding.json" > "$T/seamd.log" 2>&1 || rc=$?
[ -f "$T/welding.json" ] || fail "welding: no report (exit $rc)"
python3 - "$T/welding.json" <<'PY' || fail "welding report check"
import json, sys
r = json.load(open(sys.argv[1]))
e = r["torch_error_mm"]
assert r["passed"], r["failure"]
assert e["samples"] > 20 and 0 <= e["rms"] <= 0.1 and e["max"] <= 0.3, e
assert r["holds"] == 0, r["holds"]
PY
[ "$rc" -eq 0 ] || fail "welding: exit status $rc for a passing weld"
echo "welding scene OK"
