#!/usr/bin/env bash
# An interactive bash in the test guest, on this terminal (the guest's ttyS0).
# The devices are prepared as for the tests when GUEST_SETUP=1 (the default).
# 'exit' powers the guest off; Ctrl-A X kills QEMU.
#   BUILD_DIR (default build): its vmtest-out is the rw share, at the same path.
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
BUILD_DIR=$(cd "${BUILD_DIR:-build}" && pwd)
OUT=$BUILD_DIR/vmtest-out
mkdir -p "$OUT"
printf 'BUILD_DIR=%q\nVMTEST_FILTER=none-%s\nVMTEST_TIMEOUT=180\n' "$BUILD_DIR" "$$" > "$OUT/env"
script=-
[ "${GUEST_SETUP:-1}" = 1 ] && script=$HERE/guest-run.sh
VM_SHELL=1 exec bash "$HERE/boot.sh" "$script" "$OUT"
