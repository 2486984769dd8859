#!/usr/bin/env bash
# seam-extract on unrelated stills: by default each image is processed on its own
# (nothing carries over), with --sequence as the frames of one pass (the temporal
# minimum with an unrelated previous image then wipes the stripe). --joint auto names
# the family, or none on a flat plate; the JSON carries seam.confidence and width_mm.
set -euo pipefail
BIN="$1"; SRC="$2"
T=$(mktemp -d /tmp/seam-extract-stills.XXXXXX)
trap 'rm -rf "$T"' EXIT
"$BIN/seam-render" --scene "$SRC/config/scenes/v_groove.yaml" --out "$T/v" --frames 6 --no-centre-line > /dev/null 2>&1
"$BIN/seam-render" --scene "$SRC/config/scenes/flat.yaml" --out "$T/f" --frames 6 --no-centre-line > /dev/null 2>&1
# Flat and V-groove frames interleaved.
imgs=()
for k in 0 1 2 3 4 5; do imgs+=("$T/f/frame_00000$k.png" "$T/v/frame_00000$k.png"); done
"$BIN/seam-extract" --config "$SRC/config/sim.yaml" --joint v-groove "${imgs[@]}" > "$T/stills.jsonl"
"$BIN/seam-extract" --config "$SRC/config/sim.yaml" --joint v-groove --sequence "${imgs[@]}" > "$T/sequence.jsonl"
"$BIN/seam-extract" --config "$SRC/config/sim.yaml" --joint auto "${imgs[@]}" > "$T/auto.jsonl"
python3 - "$T" <<'PY'
import json, sys
t = sys.argv[1]
load = lambda n: [json.loads(l) for l in open(f"{t}/{n}.jsonl")]
stills, seq, auto = load("stills"), load("sequence"), load("auto")
assert len(stills) == len(seq) == len(auto) == 12
for r in stills + seq + auto:
    for k in ("image", "ok", "error", "method", "joint", "features", "seam", "gap_mm", "width_mm", "mismatch_mm",
              "area_mm2", "time_us"):
        assert k in r, (k, r)
    if r["ok"]:
        assert 0.2 <= r["seam"]["confidence"] <= 1, r
    else:
        assert r["seam"] is None and r["features"] == [] and r["error"], r
is_v = lambda r: "/v/" in r["image"]
# Independent stills: every V-groove frame read, no flat frame.
assert all(r["ok"] for r in stills if is_v(r)), [r["error"] for r in stills if is_v(r)]
assert not any(r["ok"] for r in stills if not is_v(r)), stills
# As one sequence, the minimum with the previous (flat) frame loses V-groove frames.
assert sum(r["ok"] for r in seq if is_v(r)) < 6, seq
# auto: the family, or none on the flat plate.
for r in auto:
    if is_v(r):
        assert r["ok"] and r["joint"] == "v-groove", r
    else:
        assert not r["ok"] and r["joint"] == "none", r
print("stills", sum(r["ok"] for r in stills), "sequence", sum(r["ok"] for r in seq), "auto", sum(r["ok"] for r in auto))
PY
echo OK
