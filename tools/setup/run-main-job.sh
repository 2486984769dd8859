#!/usr/bin/env bash
# The main job on an existing build tree ($1): one closed-loop simulated weld on
# the default config (docs/weld.md).
#  1. seamd --config config/sim.yaml --report: seamd starts up6-sim (UDP on
#     loopback), jogs the torch from the taught start onto the seam (approach),
#     teaches the desired image point (arc off), tracks the seam with the frames
#     rendered from the robot's own pose, stops after weld.length_mm; the weld is
#     recorded (every 5th frame, every record);
#  2. the summary: torch error against the true seam, frames, drops, holds,
#     latency; the plot is out/main-job/report.png;
#  3. seam-calib check-gains evaluates (49) for the default gains.
# CONFIG= picks another config. Idempotent: out/main-job is replaced.
set -euo pipefail
cd "$(dirname "$0")/../.."
BIN="$(cd "$1" && pwd)/bin"
CONFIG=${CONFIG:-config/sim.yaml}
OUT=${OUT:-out/main-job}
rm -rf "$OUT"; mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)

echo "== 1. closed-loop simulated weld: seamd --config $CONFIG --report $OUT/report.json"
rc=0
"$BIN/seamd" --config "$CONFIG" --report "$OUT/report.json" --record "$OUT/recording" --record-decimation 5 \
  > "$OUT/seamd.log" 2>&1 || rc=$?
echo "seamd exit status $rc ($( [ $rc -eq 0 ] && echo 'weld passed' || echo 'weld FAILED'))"

echo "== 2. summary"
python3 - "$OUT/report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
e = r["torch_error_mm"]
f = lambda x: "n/a" if x is None else f"{x:.4f}"
print(f"scene {r['scene']}, {r['transport']}, {r['mode']}, {r['speed_mm_s']} mm/s, {r['fps']} fps, "
      f"{r['length_mm']} mm weld")
print(f"taught path off the seam: {f(r['taught_path']['start_offset_mm'])} mm at the start, "
      f"{f(r['taught_path']['end_offset_mm'])} mm at the end ({r['taught_path']['yaw_deg']} deg)")
print(f"torch error after the approach: RMS {f(e['rms'])} mm, max {f(e['max'])} mm, p95 {f(e['p95'])} mm "
      f"({e['samples']} frames; bounds {e['bounds']['rms']} / {e['bounds']['max']} mm)")
for s in e["per_segment"]:
    print(f"  segment {s['segment']} ({s['kind']}): RMS {f(s['rms'])} mm, max {f(s['max'])} mm")
l = r["latency_ms"]
print(f"frames {r['frames']} (tracking {r['tracking_frames']}, features {r['features_found']}), commands {r['commands']}, "
      f"drops {r['drops']}, holds {r['holds']}; frame-to-command p50 {f(l['p50'])} ms, p99 {f(l['p99'])} ms, "
      f"max {f(l['max'])} ms")
k = r["link"]
print(f"link {k['state']}: moves ok {k['moves_ok']}, failed {k['moves_failed']}, busy retries {k['busy_retries']}, "
      f"retransmissions {k['retransmissions']}")
if "recording" in r:
    c = r["recording"]
    print(f"recording {c['dir']}: {c['records']} records, {c['frames_written']} frames "
          f"({c['frames_dropped']} dropped)")
print("PASSED" if r["passed"] else f"FAILED: {r['failure']}")
PY
echo "plot: $OUT/report.png"

echo "== 3. stability check (49) for the default gains"
"$BIN/seam-calib" check-gains --config "$CONFIG" --kp 0.5 --ki 0.05,0.01,0.02 --kd 0 --tr 4 \
  --plane-uncertainty 0.02 --focal-uncertainty 0.01 --rotation-uncertainty 1 | tail -7
exit $rc
