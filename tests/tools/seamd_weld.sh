#!/usr/bin/env bash
# A short closed-loop weld through seamd --report (up6-sim spawned over UDP,
# frames rendered from the robot's pose), checked from its report; then the
# same weld with an impossible error bound must fail with exit status 1.
set -euo pipefail
BIN="$1"; SRC="$2"
source "$(dirname "$0")/seamd_report_lib.sh"

report_config "$SRC/config/sim.yaml" "$T/weld.yaml" -e "s#length_mm: 60#length_mm: 30#" -e "s#approach_mm: 25 #approach_mm: 10 #"
rc=0
"$BIN/seamd" --config "$T/weld.yaml" --report "$T/report.json" --record "$T/rec" --record-decimation 4 \
  > "$T/seamd.log" 2>&1 || rc=$?
[ -f "$T/report.json" ] || fail "no report (exit $rc)"
python3 - "$T/report.json" "$T/rec" <<'PY' || fail "report check"
import json, os, sys
r = json.load(open(sys.argv[1]))
e = r["torch_error_mm"]
assert r["passed"], r["failure"]
assert e["samples"] > 20, e
assert 0 <= e["rms"] <= e["max"] <= 0.3 and e["rms"] <= 0.1, e
assert r["holds"] == 0 and r["drops"] == 0, (r["holds"], r["drops"])
assert r["commands"] > 20 and r["frames"] >= r["tracking_frames"] > 20, r
assert r["link"]["moves_ok"] > 20 and r["link"]["moves_failed"] == 0, r["link"]
assert 0 < r["latency_ms"]["p50"] <= r["latency_ms"]["p99"] <= r["latency_ms"]["max"], r["latency_ms"]
assert 2.5 < r["taught_path"]["start_offset_mm"] < 5.5, r["taught_path"]
rec = r["recording"]
lines = [json.loads(l) for l in open(os.path.join(sys.argv[2], "records.jsonl"))]
assert len(lines) == rec["records"] == r["frames"], (len(lines), rec, r["frames"])
pngs = os.listdir(os.path.join(sys.argv[2], "frames"))
assert len(pngs) == rec["frames_written"] > 5 and rec["frames_dropped"] == 0, (len(pngs), rec)
assert any("command" in l and "truth" in l for l in lines)
PY
[ "$rc" -eq 0 ] || fail "exit status $rc for a passing weld"
[ -s "$T/report.png" ] || fail "no plot"

# The recording replayed offline through vision and the servo reproduces the commands.
"$BIN/seamd" --config "$T/weld.yaml" --replay-recording "$T/rec" --report "$T/replay.jsonl" > "$T/replay.json" 2>"$T/seamd.log" \
  || fail "replay exit status"
python3 - "$T/replay.json" "$T/replay.jsonl" <<'PY' || fail "replay check"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["taught"] and s["commands_compared"] > 20 and s["frames_reprocessed"] > 5, s
assert s["max_pixel_diff_px"] < 0.05 and s["max_command_diff_mm"] < 0.01, s
assert sum(1 for _ in open(sys.argv[2])) == s["records"]
PY

sed -i "s#max_torch_error_mm: 0.3#max_torch_error_mm: 0.00001#" "$T/weld.yaml"
rc=0
"$BIN/seamd" --config "$T/weld.yaml" --report "$T/report2.json" > "$T/seamd.log" 2>&1 || rc=$?
[ "$rc" -eq 1 ] || fail "exit status $rc for a weld over its error bound (wanted 1)"
grep -q '"passed": false' "$T/report2.json" || fail "report does not say failed"
grep -q 'over weld.max_torch_error_mm' "$T/report2.json" || fail "failure reason missing"
echo "weld OK"
