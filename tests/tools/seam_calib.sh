#!/usr/bin/env bash
# seam-calib's command line on simulated sessions: every subcommand runs, its
# outputs (sensor fragment, text and JSON report, PNG plot) are written, existing
# files are never overwritten without --force (and nothing is written then),
# progress goes to stderr, bad views are rejected with the reason, and the exit
# codes of verify and check-gains follow their verdict.
set -euo pipefail
BIN="$1"; SRC="$2"
T=$(mktemp -d /tmp/seam-calib-cli.XXXXXX)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
C="$BIN/seam-calib"
# Runs seam-calib, keeping stdout, stderr and the exit status (never aborts the script).
run() { rc=0; "$C" "$@" >"$T/out" 2>"$T/err" || rc=$?; }
is_png() { [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ]; }
json_ok() { python3 -c 'import json, sys; json.load(open(sys.argv[1]))' "$1"; }

# Laser plane, point lists with 0.2 px noise.
run simulate laser --out "$T/laser" --noise 0.2
[ "$rc" -eq 0 ] || fail "simulate laser: exit $rc"
run simulate laser --out "$T/laser"
[ "$rc" -eq 1 ] && grep -q "exists: not overwritten (use --force)" "$T/err" || fail "simulate overwrote a session"

run laser-plane --session "$T/laser/session.yaml" --config "$T/laser/truth.yaml" --out "$T/o1"
[ "$rc" -eq 0 ] || fail "laser-plane: exit $rc: $(cat "$T/err")"
grep -q "against the simulator's truth: normal" "$T/out" || fail "laser-plane: no error against truth"
tr '\r' '\n' < "$T/err" | grep -qE '^\[ *20/ *20\]' || fail "laser-plane: no progress on stderr"
for f in sensor.yaml report.txt report.json residuals.png; do [ -s "$T/o1/$f" ] || fail "laser-plane: no $f"; done
is_png "$T/o1/residuals.png" || fail "residuals.png is not a PNG"
json_ok "$T/o1/report.json" || fail "report.json is not JSON"
cmp -s "$T/out" "$T/o1/report.txt" || fail "report.txt differs from the printed report"
# The fragment is a config seamd and check-gains load.
run check-gains --config "$T/o1/sensor.yaml" --kp 0.5 --ki 0.05,0.01,0.02 --tr 4
[ "$rc" -eq 0 ] || fail "the written sensor.yaml does not load: $(cat "$T/err")"

# No overwrite without --force, and then nothing at all is written.
sum=$(md5sum "$T/o1/sensor.yaml")
run laser-plane --session "$T/laser/session.yaml" --config "$T/laser/truth.yaml" --method planes --out "$T/o1"
[ "$rc" -eq 1 ] && grep -q "exists: not overwritten (use --force)" "$T/err" || fail "laser-plane overwrote without --force"
[ "$(md5sum "$T/o1/sensor.yaml")" = "$sum" ] || fail "sensor.yaml changed"
rm "$T/o1/sensor.yaml"
run laser-plane --session "$T/laser/session.yaml" --config "$T/laser/truth.yaml" --method planes --out "$T/o1"
[ "$rc" -eq 1 ] && [ ! -e "$T/o1/sensor.yaml" ] || fail "a refused run wrote sensor.yaml"
run laser-plane --session "$T/laser/session.yaml" --config "$T/laser/truth.yaml" --method planes --out "$T/o1" --force
[ "$rc" -eq 0 ] && grep -q "SVD+RANSAC" "$T/o1/report.txt" || fail "--force did not overwrite"
run laser-plane --session "$T/laser/session.yaml" --config "$T/laser/truth.yaml" --json
[ "$rc" -eq 0 ] && json_ok "$T/out" || fail "--json does not print JSON"

# Verify: PASS within the chapter's 0.2 mm, exit 3 against an impossible tolerance.
run simulate seam --out "$T/seam"
run verify --session "$T/seam/session.yaml" --config "$T/seam/truth.yaml"
[ "$rc" -eq 0 ] && grep -q "z_w2" "$T/out" && grep -q -- "-> PASS" "$T/out" || fail "verify: exit $rc"
run verify --session "$T/seam/session.yaml" --config "$T/seam/truth.yaml" --tolerance 0.00001
[ "$rc" -eq 3 ] && grep -q -- "-> FAIL" "$T/out" || fail "verify: exit $rc with an impossible tolerance"

# check-gains: (49) holds for the chapter's gains with T_r = 4, not with T_r = 1.5.
run check-gains --config "$SRC/config/seamtrack.yaml" --kp 0.5 --ki 0.05,0.01,0.02 --tr 4
[ "$rc" -eq 0 ] && grep -q "asymptotic stability guaranteed" "$T/out" || fail "check-gains: exit $rc"
run check-gains --config "$SRC/config/seamtrack.yaml" --kp 0.5 --ki 0.05,0.01,0.02 --tr 1.5 --json
[ "$rc" -eq 3 ] && json_ok "$T/out" && grep -q '"stable": false' "$T/out" || fail "check-gains: exit $rc for T_r = 1.5"
run check-gains --config "$SRC/config/seamtrack.yaml" --kp 0.5x --ki 0 --tr 4
[ "$rc" -eq 1 ] && grep -q "gain:" "$T/err" || fail "check-gains accepted a bad gain"

# Camera: a view without a board is rejected with the reason; then hand-eye on that camera.
run simulate camera --out "$T/cam" --views 6
{ printf 'P5\n768 576\n255\n'; head -c $((768 * 576)) /dev/zero | tr '\0' 'Z'; } > "$T/cam/zz-blank.pgm"
run camera --images "$T/cam" --board chessboard:9x6:4mm --out "$T/c1"
[ "$rc" -eq 0 ] || fail "camera: exit $rc: $(cat "$T/err")"
grep -q "zz-blank.pgm *REJECTED: chessboard not found" "$T/out" || fail "camera: blank view not rejected with its reason"
grep -q "RMS reprojection error" "$T/out" && is_png "$T/c1/residuals.png" || fail "camera: report"
run simulate hand-eye --out "$T/he" --views 6
run hand-eye --session "$T/he/session.yaml" --config "$T/c1/sensor.yaml" --out "$T/c2"
[ "$rc" -eq 0 ] || fail "hand-eye: exit $rc: $(cat "$T/err")"
for m in Tsai Park Daniilidis; do grep -q "^$m " "$T/out" || fail "hand-eye: no $m"; done
json_ok "$T/c2/report.json" || fail "hand-eye: report.json"
echo "seam-calib CLI: all checks passed"
