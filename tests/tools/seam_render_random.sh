#!/usr/bin/env bash
# seam-render --random: N frames and N JSON lines carrying the draw, the scene and the
# measurement truth; the same set seed gives the same files; --clean draws no
# disturbance; --joint limits the type; an unknown type fails.
set -euo pipefail
BIN="$1"
T=$(mktemp -d /tmp/seam-render-random.XXXXXX)
trap 'rm -rf "$T"' EXIT
"$BIN/seam-render" --random 6 --seed 1 --out "$T/a" --no-centre-line 2>/dev/null
"$BIN/seam-render" --random 6 --seed 1 --out "$T/b" --no-centre-line 2>/dev/null
"$BIN/seam-render" --random 3 --seed 1 --start 3 --out "$T/c" --no-centre-line 2>/dev/null
"$BIN/seam-render" --random 4 --seed 1 --clean --joint lap --out "$T/d" --no-centre-line 2>/dev/null
cmp "$T/a/ground_truth.jsonl" "$T/b/ground_truth.jsonl"
for k in 0 1 2 3 4 5; do cmp "$T/a/frame_00000$k.png" "$T/b/frame_00000$k.png"; done
cmp "$T/a/frame_000004.png" "$T/c/frame_000004.png"
python3 - "$T" <<'PY'
import json, sys
t = sys.argv[1]
a = [json.loads(l) for l in open(t + "/a/ground_truth.jsonl")]
assert len(a) == 6 and [j["draw"]["index"] for j in a] == list(range(6)), a
for j in a:
    for k in ("gap_mm", "width_mm", "mismatch_mm", "area_mm2", "joint", "family", "joint_visible", "scene", "draw"):
        assert k in j, (k, j)
    assert j["status"] == "ok" and j["seam_point"]["in_image"], j
    assert j["scene"]["joint"]["type"] == j["joint"] == j["draw"]["joint"], j
    assert 3 <= j["draw"]["fwhm_px"] <= 12 and abs(j["draw"]["tilt_deg"]) <= 15, j
c = [json.loads(l) for l in open(t + "/c/ground_truth.jsonl")]
assert [j["draw"]["index"] for j in c] == [3, 4, 5] and c[1]["scene"] == a[4]["scene"], c
d = [json.loads(l) for l in open(t + "/d/ground_truth.jsonl")]
assert all(j["joint"] == "lap" and not j["draw"]["disturbed"] and j["scene"]["disturbances"] == {} for j in d), d
assert all(j["gap_mm"] is None and j["mismatch_mm"] > 0 for j in d), d
PY
if "$BIN/seam-render" --random 1 --joint cone --out "$T/e" 2>"$T/err"; then exit 1; fi
grep -q "unknown joint type 'cone'" "$T/err"
echo "seam-render --random: ok"
