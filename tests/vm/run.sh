#!/usr/bin/env bash
# Boots the QEMU guest once and runs every guest test (<BUILD_DIR>/bin/vmtest-*) in it.
# Prints one result line per test and ends with "N passed, M failed".
# Exit 0 only if every test passed and at least one ran; non-zero on any failure,
# when none ran, and on a guest panic or hang.
#   BUILD_DIR       build tree holding bin/vmtest-* (default: build)
#   VMTEST_FILTER   shell pattern of test names to run (default: all), e.g. 'vmtest-v4l2'
#   VMTEST_ARGS     arguments for every test (e.g. --gtest_filter=Loopback.*)
#   VMTEST_TIMEOUT  per-test timeout in seconds (default 180)
#   VM_TIMEOUT      whole-guest timeout in seconds (default 540); see boot.sh for the rest
set -uo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
BUILD_DIR=$(cd "${BUILD_DIR:-build}" 2>/dev/null && pwd) || { echo "run: BUILD_DIR ${BUILD_DIR:-build} does not exist"; echo "0 passed, 1 failed"; exit 1; }
OUT=$BUILD_DIR/vmtest-out

tests=()
for t in "$BUILD_DIR"/bin/vmtest-*; do
  [ -x "$t" ] || continue
  name=${t##*/}
  if [ -n "${VMTEST_FILTER:-}" ]; then
    # shellcheck disable=SC2254
    case "$name" in $VMTEST_FILTER) ;; *) continue ;; esac
  fi
  tests+=("$name")
done
if [ ${#tests[@]} -eq 0 ]; then
  echo "FAIL run: no vmtest-* executables in $BUILD_DIR/bin${VMTEST_FILTER:+ matching $VMTEST_FILTER}"
  echo "0 passed, 1 failed"
  exit 1
fi

if ! bash "$HERE/setup.sh" >"$BUILD_DIR/vmtest-setup.log" 2>&1; then
  echo "FAIL run: THE QEMU GUEST CANNOT BE PREPARED ON THIS MACHINE; guest tests did not run:"
  tail -n 20 "$BUILD_DIR/vmtest-setup.log" | sed 's/^/  /'
  echo "0 passed, ${#tests[@]} failed"
  exit 2
fi

if ! qemu-system-x86_64 --version >/dev/null 2>&1; then
  echo "FAIL run: QEMU CANNOT RUN ON THIS MACHINE (qemu-system-x86_64 --version failed); guest tests did not run"
  echo "0 passed, ${#tests[@]} failed"
  exit 2
fi

rm -rf "$OUT"; mkdir -p "$OUT"
{
  printf 'BUILD_DIR=%q\n' "$BUILD_DIR"
  printf 'VMTEST_FILTER=%q\n' "${VMTEST_FILTER:-}"
  printf 'VMTEST_ARGS=%q\n' "${VMTEST_ARGS:-}"
  printf 'VMTEST_TIMEOUT=%q\n' "${VMTEST_TIMEOUT:-180}"
} > "$OUT/env"

echo "run: booting the guest for ${#tests[@]} test(s): ${tests[*]}"
bash "$HERE/boot.sh" "$HERE/guest-run.sh" "$OUT" 2>"$OUT/boot.log"
vm_rc=$?
boot_msg=$(tail -n 1 "$OUT/boot.log" 2>/dev/null)
echo "run: ${boot_msg#boot: }"

passed=0; failed=0
if [ -f "$OUT/results" ]; then
  while IFS= read -r line; do
    case "$line" in
      PASS\ *) echo "$line"; passed=$((passed + 1)) ;;
      FAIL\ *)
        echo "$line"; failed=$((failed + 1))
        name=${line#FAIL }; name=${name%% *}; name=${name%:}
        log=$OUT/$name.log; [ "$name" = guest-setup ] && log=$OUT/guest-setup.log
        [ -f "$log" ] && tail -n 25 "$log" | sed 's/^/    | /'
        ;;
    esac
  done < "$OUT/results"
fi
# Tests that never reported ran into a panic or hang of the whole guest.
for name in "${tests[@]}"; do
  if ! grep -q "^\(PASS\|FAIL\) $name " "$OUT/results" 2>/dev/null; then
    case $vm_rc in
      124) why="guest HUNG" ;; 98) why="guest PANICKED or died" ;; *) why="guest ended early (rc $vm_rc)" ;;
    esac
    echo "FAIL $name (did not finish: $why; console: $OUT/console.log)"
    failed=$((failed + 1))
  fi
done
if [ $vm_rc -ne 0 ] || ! grep -q '^DONE$' "$OUT/results" 2>/dev/null; then
  echo "FAIL guest: the guest run did not complete: ${boot_msg#boot: }; last console lines:"
  tail -n 15 "$OUT/console.log" 2>/dev/null | sed 's/^/    | /'
  failed=$((failed + 1))
fi
echo "$passed passed, $failed failed"
[ $failed -eq 0 ] && [ $passed -gt 0 ]
