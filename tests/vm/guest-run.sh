#!/bin/sh
# Runs inside the guest (PID 1's chroot, as root): prepares the devices every
# guest test relies on, then runs each vmtest-* of the build tree with a timeout.
# Results: one line per test in $VMTEST_OUT/results, logs in $VMTEST_OUT/<test>.log.
# Settings come from $VMTEST_OUT/env, written by run.sh.
. "$VMTEST_OUT/env"
RESULTS=$VMTEST_OUT/results
: > "$RESULTS"
setup_log=$VMTEST_OUT/guest-setup.log
fail_setup() { echo "FAIL guest-setup: $*" >> "$RESULTS"; }

{
  # vivid: video0 = capture, video1 = output (node_types 0x101), numbers fixed so a
  # disconnected and reconnected device comes back at the same node.
  modprobe vivid n_devs=1 node_types=0x101 vid_cap_nr=0 vid_out_nr=1 || fail_setup "modprobe vivid"
  modprobe -a vcan can_raw can_bcm can_isotp || fail_setup "modprobe vcan can_raw can_bcm can_isotp"
  { ip link add dev vcan0 type vcan && ip link set up vcan0; } || fail_setup "vcan0"
  ls -l /dev/video* ; ip -br link
} > "$setup_log" 2>&1

ran=0
for t in "$BUILD_DIR"/bin/vmtest-*; do
  [ -x "$t" ] || continue
  name=${t##*/}
  if [ -n "${VMTEST_FILTER:-}" ]; then
    case "$name" in $VMTEST_FILTER) ;; *) continue ;; esac
  fi
  ran=$((ran + 1))
  mkdir -p "$VMTEST_OUT/$name"
  t0=$(cut -d' ' -f1 /proc/uptime)
  echo "VMTEST: running $name"
  # shellcheck disable=SC2086
  (cd "$VMTEST_OUT/$name" && VMTEST_ARTIFACTS="$VMTEST_OUT/$name" \
     timeout -k 5 "$VMTEST_TIMEOUT" "$t" ${VMTEST_ARGS:-}) > "$VMTEST_OUT/$name.log" 2>&1
  rc=$?
  t1=$(cut -d' ' -f1 /proc/uptime)
  secs=$(awk -v a="$t0" -v b="$t1" 'BEGIN{printf "%.1f", b-a}')
  if [ $rc -eq 0 ]; then
    echo "PASS $name (${secs} s)" >> "$RESULTS"
  elif [ $rc -eq 124 ] || [ $rc -eq 137 ]; then
    echo "FAIL $name (timed out after $VMTEST_TIMEOUT s)" >> "$RESULTS"
  else
    echo "FAIL $name (exit $rc, ${secs} s)" >> "$RESULTS"
  fi
done
[ $ran -gt 0 ] || echo "FAIL guest-run: no vmtest-* visible in the guest at $BUILD_DIR/bin" >> "$RESULTS"
echo "DONE" >> "$RESULTS"
sync
exit 0
