#!/usr/bin/env bash
# up6-sim as a binary and seamctl robot against it, on loopback and a pty: the printed
# listen lines, every command on UDP, TCP and serial, exit codes, a refused move's
# named code, and the loopback-only default. (CAN: vmtest-can-cli in the QEMU guest.)
set -uo pipefail
BIN=$1
T=$(mktemp -d)
SIM=
cleanup() { [ -n "$SIM" ] && kill "$SIM" 2>/dev/null; wait 2>/dev/null; rm -rf "$T"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; echo "--- up6-sim stdout"; cat "$T/sim.out"; echo "--- stderr"; cat "$T/sim.err"; exit 1; }

"$BIN/up6-sim" --udp 127.0.0.1:0 --tcp 127.0.0.1:0 --serial-pty >"$T/sim.out" 2>"$T/sim.err" &
SIM=$!
for _ in $(seq 100); do [ "$(wc -l <"$T/sim.out")" -ge 3 ] && break; sleep 0.05; done
[ "$(wc -l <"$T/sim.out")" -eq 3 ] || fail "expected 3 listen lines"
grep -Eq '^udp 127\.0\.0\.1:[0-9]+$' "$T/sim.out" || fail "udp line"
grep -Eq '^tcp 127\.0\.0\.1:[0-9]+$' "$T/sim.out" || fail "tcp line"
grep -Eq '^serial /dev/pts/[0-9]+$' "$T/sim.out" || fail "serial line"
UDP=(--transport udp --address "$(awk '/^udp/{print $2}' "$T/sim.out")")
TCP=(--transport tcp --address "$(awk '/^tcp/{print $2}' "$T/sim.out")")
SER=(--transport serial --device "$(awk '/^serial/{print $2}' "$T/sim.out")")

run() {  # expected-exit-code pattern args...
  local want=$1 pat=$2; shift 2
  local out rc
  out=$("$BIN/seamctl" robot "$@" 2>&1); rc=$?
  [ "$rc" -eq "$want" ] || fail "seamctl robot $* exited $rc (want $want): $out"
  grep -Eq "$pat" <<<"$out" || fail "seamctl robot $*: no /$pat/ in: $out"
}
for link in UDP TCP SER; do
  declare -n a=$link
  run 0 'answer 3: ' ping -n 3 "${a[@]}"
  run 0 'servo=1 hold=0 alarm=0' status "${a[@]}"
  run 0 'move accepted' jog "${a[@]}" --dx 0.2 --speed 20
  sleep 0.1  # the move runs (0.2 mm at 20 mm/s, plus the lag)
  run 0 '\(base frame\)' position "${a[@]}"
done
run 0 'hold: ok' hold on "${UDP[@]}"
run 1 'command hold \(0x2050\)' jog "${TCP[@]}" --dx 0.2 --speed 20
run 1 'command hold \(0x2050\)' jog "${SER[@]}" --dx 0.2 --speed 20
run 0 'hold: ok' hold off "${SER[@]}"
run 0 'move accepted' jog "${UDP[@]}" --dx -0.6 --speed 20
sleep 0.2
# Three 0.2-mm jogs and one of -0.6 mm: back at X = 0.
run 0 '^X -?0\.00[0-2] ' position "${TCP[@]}"
# Held again: jog --release-hold releases and moves in one call.
run 0 'hold: ok' hold on "${UDP[@]}"
run 0 '^hold released$' jog "${TCP[@]}" --release-hold --dx 0.2 --speed 20
run 0 'servo=1 hold=0 alarm=0' status "${SER[@]}"
sleep 0.2
run 0 '^X 0\.(199|20[01]) ' position "${UDP[@]}"
kill "$SIM"; wait "$SIM"; SIM=
grep -q '^up6-sim: 5 moves executed' "$T/sim.err" || fail "moves executed"

# Loopback only unless told otherwise; nothing to serve is an error.
if "$BIN/up6-sim" --udp 10.1.2.3:10040 >"$T/o" 2>"$T/e"; then fail "non-loopback accepted"; fi
grep -q 'not loopback; pass --any-address' "$T/e" || fail "non-loopback message: $(cat "$T/e")"
if "$BIN/up6-sim" >"$T/o" 2>"$T/e"; then fail "no listener accepted"; fi
echo "PASS"
