#!/usr/bin/env bash
# The main job on an existing build tree: $1 = build dir.
set -euo pipefail
cd "$(dirname "$0")/../.."
BIN="$1/bin"
CONFIG=${CONFIG:-config/sim.yaml}
OUT=${OUT:-out/main-job}
mkdir -p "$OUT"
echo "== seamtrack main job: config $CONFIG, output $OUT"
"$BIN"/seam-calib check-gains --config "$CONFIG" --kp 0.5 --ki 0.05,0.01,0.02 --kd 0 --tr 4
