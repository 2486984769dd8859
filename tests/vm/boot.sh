#!/usr/bin/env bash
# Boots the test guest under QEMU (TCG, no KVM needed) and runs one guest script
# (a host path: the host's / is the guest's /, read-only under an overlay).
# Usage: boot.sh <guest-script> <outdir>     (outdir: the guest's rw share, same path)
# Exit status: the guest script's; 98 when the guest ended without reporting one
# (kernel panic, init died); 124 when it hung past VM_TIMEOUT seconds.
# The console goes to <outdir>/console.log (and to stderr with VM_VERBOSE=1).
#   VM_TIMEOUT (s, default 540), VM_SMP (default nproc, max 2), VM_MEM (MiB, default 1024),
#   VM_APPEND (extra kernel arguments), VM_SHELL=1 (interactive shell on this terminal)
set -uo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
SCRIPT=${1:?usage: boot.sh <guest-script> <outdir>}
OUT=${2:?usage: boot.sh <guest-script> <outdir>}
case "$SCRIPT$OUT" in *[[:space:]]*) echo "boot: paths travel on the kernel command line: no spaces" >&2; exit 2 ;; esac
mkdir -p "$OUT"
command -v qemu-system-x86_64 >/dev/null || { echo "boot: qemu-system-x86_64 not found (run tests/vm/setup.sh)" >&2; exit 2; }
eval "$(bash "$HERE/setup.sh" --print-env)" || { echo "boot: tests/vm/setup.sh failed" >&2; exit 2; }

smp=${VM_SMP:-$(nproc)}; [ "$smp" -gt 2 ] && smp=2
append="console=ttyS0 quiet loglevel=4 panic=-1 vmtest.out=$OUT ${VM_APPEND:-}"
if [ "${VM_SHELL:-0}" = 1 ]; then append="$append vmtest.shell=1"; fi
[ "$SCRIPT" != - ] && append="$append vmtest.script=$SCRIPT"

qemu=(qemu-system-x86_64
  -machine q35 -accel tcg,thread=multi -cpu max -smp "$smp" -m "${VM_MEM:-1024}"
  -nographic -no-reboot -nic none
  -kernel "$VM_KERNEL" -initrd "$VM_INITRD" -append "$append"
  -fsdev local,id=hostroot,path=/,security_model=none,readonly=on,multidevs=remap
  -device virtio-9p-pci,fsdev=hostroot,mount_tag=hostroot
  -fsdev local,id=out,path="$OUT",security_model=none
  -device virtio-9p-pci,fsdev=out,mount_tag=out
  -device isa-debug-exit,iobase=0xf4,iosize=4)

start=$(date +%s.%N)
if [ "${VM_SHELL:-0}" = 1 ]; then
  "${qemu[@]}"; st=$?
else
  if [ "${VM_VERBOSE:-0}" = 1 ]; then
    timeout --foreground -k 5 "${VM_TIMEOUT:-540}" "${qemu[@]}" </dev/null 2>&1 | tee "$OUT/console.log" >&2
  else
    timeout --foreground -k 5 "${VM_TIMEOUT:-540}" "${qemu[@]}" </dev/null >"$OUT/console.log" 2>&1
  fi
  st=${PIPESTATUS[0]}
fi
wall=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN{printf "%.1f", b-a}')
if [ "$st" -eq 124 ] || [ "$st" -eq 137 ]; then
  echo "boot: guest HUNG: killed after ${VM_TIMEOUT:-540} s (console: $OUT/console.log)" >&2
  exit 124
fi
# isa-debug-exit: status = (guest rc << 1) | 1. Anything else: the guest never reported.
# qemu's own failures (bad option, missing kernel) exit 1 too, which reads as guest
# rc 0: believe it only if the guest printed its VMTEST_RC line.
if [ $((st & 1)) -eq 1 ] && { [ "${VM_SHELL:-0}" = 1 ] || grep -q "VMTEST_RC=" "$OUT/console.log"; }; then
  rc=$((st >> 1))
  echo "boot: guest rc=$rc, wall ${wall} s" >&2
  exit "$rc"
fi
reason="qemu exited $st without a guest status (QEMU could not run the guest?)"
grep -q "Kernel panic" "$OUT/console.log" 2>/dev/null && reason="guest kernel PANIC: $(grep -m1 'Kernel panic' "$OUT/console.log")"
echo "boot: $reason (console: $OUT/console.log)" >&2
exit 98
