#!/usr/bin/env bash
# seam-extract --measure-profile on rendered frames of the welding scene: the
# printed skew is the scene's optics skew (1.7) within 0.1, with a config line;
# frames without a stripe measure nothing (exit 1).
set -euo pipefail
BIN="$1"; SRC="$2"
T=$(mktemp -d /tmp/seam-extract-profile.XXXXXX)
trap 'rm -rf "$T"' EXIT
"$BIN/seam-render" --scene "$SRC/config/scenes/weld_v_groove_welding.yaml" --out "$T/f" --frames 20 > /dev/null 2>&1
"$BIN/seam-extract" --config "$SRC/config/sim-welding.yaml" --measure-profile "$T"/f/frame_*.png > "$T/out.txt"
cat "$T/out.txt"
python3 - "$T/out.txt" <<'PY'
import re, sys
t = open(sys.argv[1]).read()
m = re.search(r"^skew ([\d.]+) spread ([\d.]+) columns (\d+) frames (\d+) of 20$", t, re.M)
assert m, t
assert abs(float(m.group(1)) - 1.7) <= 0.1 and int(m.group(3)) > 1000 and int(m.group(4)) == 20, t
c = re.search(r"^stripe: \{skew: ([\d.]+)\}$", t, re.M)
assert c and abs(float(c.group(1)) - float(m.group(1))) <= 0.005, t
PY
# A black frame: no stripe column, exit status 1.
python3 - "$T/f/frame_000000.png" "$T/black.png" <<'PY'
import sys, zlib, struct
# The rendered frame's size from its PNG header; a black 8-bit grey PNG of that size.
w, h = struct.unpack(">II", open(sys.argv[1], "rb").read()[16:24])
raw = b"".join(b"\0" + bytes(w) for _ in range(h))
chunk = lambda k, d: struct.pack(">I", len(d)) + k + d + struct.pack(">I", zlib.crc32(k + d) & 0xffffffff)
open(sys.argv[2], "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0)) +
                              chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
PY
rc=0
"$BIN/seam-extract" --config "$SRC/config/sim-welding.yaml" --measure-profile "$T/black.png" > /dev/null 2>&1 || rc=$?
[ "$rc" -eq 1 ] || { echo "FAIL: black frame: exit status $rc, expected 1"; exit 1; }
echo OK
