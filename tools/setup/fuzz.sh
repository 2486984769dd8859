#!/usr/bin/env bash
# Builds the libFuzzer targets with clang in build-fuzz and runs each for
# FUZZ_SECONDS (default 20), starting from tests/fuzz/corpus/<name>. Fails on
# any crash, leak, sanitizer report or timeout; the reproducer is left in
# build-fuzz/artifacts/.
#   FUZZ_SECONDS  seconds per target (default 20)
#   FUZZ_TARGETS  space-separated subset (default: all)
#   BUILD_DIR     default build-fuzz
#   JOBS          compile jobs and fuzzers run at once (default 2)
set -euo pipefail
cd "$(dirname "$0")/../.."

BUILD_DIR=${BUILD_DIR:-build-fuzz}
FUZZ_SECONDS=${FUZZ_SECONDS:-20}
TARGETS=${FUZZ_TARGETS:-"hses_answer hostctrl_reply bsc_receiver can_frames config_yaml scene_yaml vision_frames status_requests recording_records"}
JOBS=${JOBS:-2}

# Line tables only: enough for the sanitizers' reports, a fraction of -g's cost.
CC=clang CXX=clang++ cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -gline-tables-only -DNDEBUG" -DSEAMTRACK_UNITY="${UNITY:-ON}" \
  $(command -v ld.lld >/dev/null && echo -DCMAKE_EXE_LINKER_FLAGS=-fuse-ld=lld) \
  -DSEAMTRACK_FUZZ=ON -DSEAMTRACK_BENCHMARKS=OFF >/dev/null
# shellcheck disable=SC2086
cmake --build "$BUILD_DIR" -j "$JOBS" --target $(for t in $TARGETS; do printf 'fuzz-%s ' "$t"; done)

mkdir -p "$BUILD_DIR/artifacts"
# One fuzzer per core (JOBS at a time), each for its full FUZZ_SECONDS; the
# summary is printed in the targets' order.
run_one() {
  local t=$1 work="$BUILD_DIR/corpus/$1"  # grows; the seeds in the tree stay as they are
  mkdir -p "$work"
  local rc=0
  "$BUILD_DIR/bin/fuzz-$t" -max_total_time="$FUZZ_SECONDS" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$BUILD_DIR/artifacts/$t-" \
    "$work" "tests/fuzz/corpus/$t" >"$BUILD_DIR/artifacts/$t.log" 2>&1 || rc=$?
  echo "$rc" >"$BUILD_DIR/artifacts/$t.rc"
}
echo "fuzz: ${FUZZ_SECONDS} s per target, $JOBS at a time: $TARGETS"
running=0
for t in $TARGETS; do
  rm -f "$BUILD_DIR/artifacts/$t.rc"
  run_one "$t" &
  running=$((running + 1))
  if [ "$running" -ge "$JOBS" ]; then wait -n || true; running=$((running - 1)); fi
done
wait

failed=0
for t in $TARGETS; do
  if [ "$(cat "$BUILD_DIR/artifacts/$t.rc" 2>/dev/null)" != 0 ]; then
    echo "fuzz-$t: FAILED (see $BUILD_DIR/artifacts/$t.log)"
    tail -n 40 "$BUILD_DIR/artifacts/$t.log"
    failed=1
  else
    grep -E "stat::number_of_executed_units|cov:" "$BUILD_DIR/artifacts/$t.log" | tail -n 2 | sed "s/^/fuzz-$t: /"
  fi
done
exit $failed
