#!/usr/bin/env bash
# vmtest-can-cli (QEMU guest, vcan0): the up6-sim binary as a CAN gateway and the
# seamctl robot commands against it, as robot_cli.sh does for UDP, TCP and serial:
# the listen line, ping/status/position/jog outputs and exit codes, jogs that move the
# reported position by the commanded amount (also a repeat of an identical jog from a
# new host session), refused jogs (out of the CAN range, while held), the gateway's
# watchdog hold between sessions, and moves under CAN frame loss and corruption.
set -uo pipefail
BIN=$(cd "$(dirname "$0")" && pwd)
IFACE=${1:-vcan0}
T=$(mktemp -d)
SIM=
cleanup() { [ -n "$SIM" ] && kill "$SIM" 2>/dev/null; wait 2>/dev/null; rm -rf "$T"; }
trap cleanup EXIT
# Stops up6-sim first: its summary on stderr counts the gateway's watchdog holds.
fail() {
  echo "FAIL: $*"
  [ -n "$SIM" ] && { kill "$SIM"; wait "$SIM"; SIM=; }
  echo "--- up6-sim stdout"; cat "$T/sim.out"; echo "--- stderr"; cat "$T/sim.err"; exit 1
}
pass() { echo "PASS $*"; }

start_sim() {  # up6-sim flags...
  "$BIN/up6-sim" --can "$IFACE" "$@" >"$T/sim.out" 2>"$T/sim.err" &
  SIM=$!
  for _ in $(seq 200); do [ -s "$T/sim.out" ] && break; sleep 0.05; done
  [ "$(cat "$T/sim.out")" = "can $IFACE" ] || fail "listen line: want 'can $IFACE'"
}
stop_sim() {  # expected moves executed, expected watchdog holds
  kill "$SIM"; wait "$SIM"; local rc=$?; SIM=
  [ $rc -eq 0 ] || fail "up6-sim exited $rc on SIGTERM"
  grep -q "^up6-sim: $1 moves executed, .*, $2 watchdog holds$" "$T/sim.err" || fail "want $1 moves executed, $2 watchdog holds"
  pass "up6-sim stopped cleanly, $1 moves executed, $2 watchdog holds"
}
# A loaded host stalls the guest for seconds (CI: >= 5 s once). 1 s per attempt,
# 10 retries and a 30 s link timeout ride that out: a session whose link went down
# meanwhile would hold the robot on recovery (docs/protocol.md) and refuse the next
# jog. Retries and link timeout come from --config, the rest from the flags.
cat >"$T/patient.yaml" <<YAML
robot: {transport: can, timeout_s: 0.2, retries: 10, link_timeout_s: 30}
YAML
CAN=(--config "$T/patient.yaml" --transport can --interface "$IFACE" --timeout 1)
run() {  # expected-exit-code pattern args...
  local want=$1 pat=$2; shift 2
  local rc
  OUT=$("$BIN/seamctl" robot "$@" 2>&1); rc=$?
  [ "$rc" -eq "$want" ] || fail "seamctl robot $* exited $rc (want $want): $OUT"
  grep -Eq "$pat" <<<"$OUT" || fail "seamctl robot $*: no /$pat/ in: $OUT"
  pass "seamctl robot $* -> $rc /$pat/"
}
x_now() { run 0 '\(base frame\)' position "$@"; X=$(awk '$1 == "X" {print $2}' <<<"$OUT"); }
# Polls the reported X until it is within 2 um of $1 (the move runs, then the lag).
wait_x() {
  local want=$1; shift
  for _ in $(seq 40); do
    x_now "$@"
    awk -v x="$X" -v w="$want" 'BEGIN{d=x-w; exit !(d <= 0.002 && d >= -0.002)}' && return 0
    sleep 0.1
  done
  fail "X stayed at $X, want $want"
}
add() { awk -v a="$1" -v b="$2" 'BEGIN{printf "%.3f", a+b}'; }

# 1. Every command, one seamctl session each. The gateway watchdog (10 min) is far
#    longer than any gap between sessions, also on a host that stalls the guest for
#    seconds (CI saw a hold off, then a jog refused 'command hold'); part 2 checks the
#    default one.
LONG_WATCHDOG=(--can-watchdog-ms 600000)
start_sim "${LONG_WATCHDOG[@]}"
run 0 '^can link to '"$IFACE"'$' ping -n 1 "${CAN[@]}"
run 0 'answer 3: ' ping -n 3 "${CAN[@]}"
run 0 'servo=1 hold=0 alarm=0' status "${CAN[@]}"
x_now "${CAN[@]}"; X0=$X
run 0 'move accepted' jog "${CAN[@]}" --dx 0.2 --speed 20
wait_x "$(add "$X0" 0.2)" "${CAN[@]}"
# The same move again from a new session: same first sequence number and CRC as the
# last one the gateway executed, yet a new move, not a retransmission.
run 0 'move accepted' jog "${CAN[@]}" --dx 0.2 --speed 20
wait_x "$(add "$X0" 0.4)" "${CAN[@]}"
run 1 'move: not expressible on this transport' jog "${CAN[@]}" --dx 40 --speed 20
run 0 'hold: ok' hold on "${CAN[@]}"
run 0 'servo=1 hold=1 alarm=0' status "${CAN[@]}"
run 1 'command hold \(0x2050\)' jog "${CAN[@]}" --dx 0.2 --speed 20
run 0 'hold: ok' hold off "${CAN[@]}"
run 0 'move accepted' jog "${CAN[@]}" --dx -0.4 --speed 20
wait_x "$X0" "${CAN[@]}"
stop_sim 3 0

# 2. The default gateway watchdog (250 ms): a host that goes quiet leaves the robot
#    held, and the next session's jog is refused unless it releases the hold itself.
start_sim
run 0 'servo=1 hold=0 alarm=0' status "${CAN[@]}"
sleep 1
run 0 'servo=1 hold=1 alarm=0' status "${CAN[@]}"
run 1 'command hold \(0x2050\)' jog "${CAN[@]}" --dx 0.2 --speed 20
# Release and move in one session: the watchdog has no gap to hold the arm in.
x_now "${CAN[@]}"; X0=$X
run 0 'move accepted' jog "${CAN[@]}" --release-hold --dx 0.2 --speed 20
grep -q '^hold released$' <<<"$OUT" || fail "jog --release-hold: no 'hold released' in: $OUT"
wait_x "$(add "$X0" 0.2)" "${CAN[@]}"
# Quiet again: the watchdog holds the arm a second time.
sleep 1
run 0 'servo=1 hold=1 alarm=0' status "${CAN[@]}"
stop_sim 1 2

# 3. 10 % of the frames the gateway receives dropped, 5 % with a flipped bit (its own
#    answers too): every command still succeeds through retries, each jog executes once.
cat >"$T/robot.yaml" <<YAML
robot: {transport: can, can: {interface: $IFACE}, timeout_s: 0.1, retries: 10, link_timeout_s: 10}
YAML
LOSSY=(--config "$T/robot.yaml")
start_sim "${LONG_WATCHDOG[@]}" --seed 6 --drop 0.1 --corrupt 0.05
run 0 'answer 10: ' ping -n 10 "${LOSSY[@]}"
x_now "${LOSSY[@]}"; X0=$X
for i in 1 2 3 4 5; do run 0 'move accepted' jog "${LOSSY[@]}" --dx 0.1 --speed 50; done
wait_x "$(add "$X0" 0.5)" "${LOSSY[@]}"
stop_sim 5 0
awk '{for (i = 1; i < NF; i++) if ($(i+1) ~ /^(dropped|corrupted),?$/ && $i == 0) bad = 1} END {exit bad}' \
  "$T/sim.err" || fail "faults not injected"
pass "faults injected: $(cat "$T/sim.err")"
echo "PASS: all checks"
