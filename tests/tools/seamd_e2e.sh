#!/usr/bin/env bash
# seamd end to end on real kernel paths: replayed simulator frames, up6-sim over
# UDP on loopback, the status socket driven by seamctl. Checks teach → start →
# tracking with acknowledged moves, hold/resume, live set, restart-only refusal,
# a bad request, and a clean SIGTERM (exit 0, robot held).
set -euo pipefail
BIN="$1"; SRC="$2"
T=$(mktemp -d /tmp/seamd-e2e.XXXXXX)
PORT=$(( 20000 + RANDOM % 20000 ))
cleanup() { kill "${SIM_PID:-}" "${SEAMD_PID:-}" 2>/dev/null || true; rm -rf "$T"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; echo "--- seamd log"; tail -30 "$T/seamd.log" || true; exit 1; }

"$BIN/seam-render" --scene "$SRC/config/scenes/v_groove.yaml" --out "$T/frames" --frames 60 >/dev/null
cat > "$T/seamd.yaml" <<YAML
capture: {source: replay, fps: 50, timeout_ms: 500, replay: {dir: $T/frames, loop: true}}
robot: {transport: udp, udp: {address: 127.0.0.1:$PORT}}
status: {socket: $T/seamd.sock}
log: {level: info, sink: plain}
YAML
"$BIN/up6-sim" --udp 127.0.0.1:$PORT > "$T/up6.log" 2>&1 & SIM_PID=$!
"$BIN/seamd" --config "$T/seamd.yaml" > "$T/seamd.log" 2>&1 & SEAMD_PID=$!
C() { "$BIN/seamctl" --socket "$T/seamd.sock" "$@"; }
# Generous bounds, not timings: under TSan on a loaded machine start-up takes long.
for _ in $(seq 1200); do
  [ -S "$T/seamd.sock" ] && break
  kill -0 "$SEAMD_PID" 2>/dev/null || fail "seamd exited before serving"
  sleep 0.1
done
[ -S "$T/seamd.sock" ] || fail "no status socket after 120 s"

state() { C --json status | python3 -c 'import json,sys; print(json.load(sys.stdin)["state"])'; }
wait_state() { for _ in $(seq 300); do [ "$(state)" = "$1" ] && return 0; sleep 0.1; done; fail "state $(state), wanted $1"; }

[ "$(state)" = idle ] || fail "not idle at start"
C start >/dev/null
for _ in $(seq 300); do C --json status | grep -q '"reason":"not taught: teach first"' && break; sleep 0.1; done
C --json status | grep -q '"reason":"not taught: teach first"' || fail "start before teach was not refused"
C teach >/dev/null
for _ in $(seq 300); do C --json status | grep -q '"taught":true' && break; sleep 0.1; done
C --json status | grep -q '"taught":true' || fail "teach did not record a point"
C start >/dev/null; wait_state tracking
moves_ok() { C --json stats | python3 -c 'import json,sys; s=json.load(sys.stdin); print(s["link"]["moves_ok"])'; }
for _ in $(seq 300); do ok=$(moves_ok); [ "$ok" -gt 10 ] && break; sleep 0.1; done
[ "$ok" -gt 10 ] || fail "only $ok moves acknowledged in 30 s"
C hold >/dev/null; wait_state hold
C resume >/dev/null; wait_state tracking
C set control.kp 0.4 >/dev/null || fail "live set refused"
C --json get control.kp | grep -q '0.4' || fail "live set not visible"
C set control.limits.max_step_correction_mm 0.2 >/dev/null || fail "live set of the per-step correction limit refused"
C --json get control.limits.max_step_correction_mm | grep -q '0.2' || fail "per-step correction limit not visible"
C set control.path_gate_mm 0.8 >/dev/null || fail "live set of the path gate refused"
if C set rt.enforce true 2>"$T/err"; then fail "restart-only key accepted"; fi
grep -q "restart-only" "$T/err" || fail "restart-only refusal unclear: $(cat "$T/err")"
if C set control.kp banana 2>"$T/err"; then fail "bad value accepted"; fi
grep -q "expected a number" "$T/err" || fail "bad value message unclear: $(cat "$T/err")"
kill -TERM "$SEAMD_PID"; rc=0; wait "$SEAMD_PID" || rc=$?
SEAMD_PID=
[ "$rc" -eq 0 ] || fail "seamd exit status $rc on SIGTERM"
grep -q "holding the robot" "$T/seamd.log" || fail "no hold on shutdown"
[ ! -e "$T/seamd.sock" ] || fail "socket left behind"
echo "seamd e2e: moves acknowledged $ok, hold/resume, live set, clean SIGTERM"
echo "1 passed, 0 failed"
