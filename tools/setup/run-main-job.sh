#!/usr/bin/env bash
# The main job on an existing build tree ($1): a simulated weld, end to end.
#  1. seam-render draws a V-groove weld with ground truth (SCENE= picks another,
#     e.g. config/scenes/v_groove_welding.yaml with arc light, spatter, reflections);
#  2. seam-extract finds the seam in every frame, scored against the ground truth;
#  3. seamd tracks the replayed frames (teach, start) and commands up6-sim over
#     UDP on loopback; seamctl drives it through the status socket;
#  4. seam-calib check-gains evaluates (49) for the default gains.
# The closed-loop weld (frames rendered from the robot's own pose) is the next step
# (issue: hybrid visual servoing); until then the frames follow the taught path.
set -euo pipefail
cd "$(dirname "$0")/../.."
BIN="$(cd "$1" && pwd)/bin"
CONFIG=${CONFIG:-config/sim.yaml}
SCENE=${SCENE:-config/scenes/v_groove.yaml}
OUT=${OUT:-out/main-job}
FRAMES=${FRAMES:-200}
rm -rf "$OUT"; mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)

echo "== 1. render $FRAMES frames of $SCENE"
"$BIN/seam-render" --scene "$SCENE" --out "$OUT/frames" --frames "$FRAMES" | tail -1

echo "== 2. extract features ($CONFIG)"
"$BIN/seam-extract" --config "$CONFIG" "$OUT"/frames/frame_*.png > "$OUT/features.jsonl"
python3 - "$OUT/frames/ground_truth.jsonl" "$OUT/features.jsonl" <<'PY'
import json, math, sys
truth = [json.loads(l) for l in open(sys.argv[1])]
found = [json.loads(l) for l in open(sys.argv[2])]
errs, errs_mm, missed = [], [], 0
for t, f in zip(truth, found):
    if not t["seam_point"]["on_stripe"]:
        continue
    if not f["ok"]:
        missed += 1
        continue
    tp, fp = t["seam_point"]["pixel"], (f["seam"]["u"], f["seam"]["v"])
    errs.append(math.hypot(tp[0] - fp[0], tp[1] - fp[1]))
    tc, fc = t["seam_point"]["camera_mm"], (f["seam"]["x"], f["seam"]["y"], f["seam"]["z"])
    errs_mm.append(math.dist(tc, fc))
rms = lambda v: math.sqrt(sum(x * x for x in v) / len(v)) if v else float("nan")
times = sorted(f["time_us"] for f in found if "time_us" in f)
print(f"seam point: {len(errs)} frames found, {missed} missed; error RMS {rms(errs):.3f} px "
      f"(max {max(errs, default=float('nan')):.3f}), 3-D RMS {rms(errs_mm):.4f} mm; "
      f"extraction median {times[len(times)//2]:.0f} us")
PY

echo "== 3. seamd tracking the replayed weld, up6-sim over UDP"
PORT=$(( 20000 + RANDOM % 20000 ))
cat > "$OUT/seamd.yaml" <<YAML
$(grep -v '^capture:\|^robot:\|^status:' "$CONFIG" | sed '/^  replay:/d')
capture: {source: replay, fps: 25, timeout_ms: 500, replay: {dir: $OUT/frames}}
robot: {transport: udp, udp: {address: 127.0.0.1:$PORT}}
status: {socket: $OUT/seamd.sock}
YAML
"$BIN/up6-sim" --udp 127.0.0.1:$PORT > "$OUT/up6-sim.log" 2>&1 & SIM=$!
"$BIN/seamd" --config "$OUT/seamd.yaml" > "$OUT/seamd.log" 2>&1 & SEAMD=$!
trap 'kill $SIM $SEAMD 2>/dev/null || true' EXIT
C() { "$BIN/seamctl" --socket "$OUT/seamd.sock" "$@"; }
for _ in $(seq 100); do [ -S "$OUT/seamd.sock" ] && break; sleep 0.1; done
C teach > /dev/null; sleep 1
C start > /dev/null
# Until the replay ends.
for _ in $(seq 600); do C --json status | grep -q '"end_of_stream":true' && break; sleep 0.1; done
C status
C stats
kill -TERM $SEAMD; wait $SEAMD
echo "seamd exit status $?"

echo "== 4. stability check (49) for the default gains"
"$BIN/seam-calib" check-gains --config "$CONFIG" --kp 0.5 --ki 0.05,0.01,0.02 --kd 0 --tr 4 \
  --plane-uncertainty 0.02 --focal-uncertainty 0.01 --rotation-uncertainty 1 | tail -7
