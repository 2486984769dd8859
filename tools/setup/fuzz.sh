#!/usr/bin/env bash
# Builds the libFuzzer targets with clang in build-fuzz and runs each for
# FUZZ_SECONDS (default 20), starting from tests/fuzz/corpus/<name>. Fails on
# any crash, leak, sanitizer report or timeout; the reproducer is left in
# build-fuzz/artifacts/.
#   FUZZ_SECONDS  seconds per target (default 20)
#   FUZZ_TARGETS  space-separated subset (default: all)
#   BUILD_DIR     default build-fuzz
set -euo pipefail
cd "$(dirname "$0")/../.."

BUILD_DIR=${BUILD_DIR:-build-fuzz}
FUZZ_SECONDS=${FUZZ_SECONDS:-20}
TARGETS=${FUZZ_TARGETS:-"hses_answer hostctrl_reply bsc_receiver can_frames config_yaml scene_yaml vision_frames status_requests"}
JOBS=${JOBS:-2}

CC=clang CXX=clang++ cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSEAMTRACK_FUZZ=ON -DSEAMTRACK_BENCHMARKS=OFF >/dev/null
# shellcheck disable=SC2086
cmake --build "$BUILD_DIR" -j "$JOBS" --target $(for t in $TARGETS; do printf 'fuzz-%s ' "$t"; done)

mkdir -p "$BUILD_DIR/artifacts"
failed=0
for t in $TARGETS; do
  work="$BUILD_DIR/corpus/$t"  # grows; the seeds in the tree stay as they are
  mkdir -p "$work"
  echo "fuzz-$t: ${FUZZ_SECONDS} s"
  if ! "$BUILD_DIR/bin/fuzz-$t" -max_total_time="$FUZZ_SECONDS" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$BUILD_DIR/artifacts/$t-" \
      "$work" "tests/fuzz/corpus/$t" >"$BUILD_DIR/artifacts/$t.log" 2>&1; then
    echo "fuzz-$t: FAILED (see $BUILD_DIR/artifacts/$t.log)"
    tail -n 40 "$BUILD_DIR/artifacts/$t.log"
    failed=1
  else
    grep -E "stat::number_of_executed_units|cov:" "$BUILD_DIR/artifacts/$t.log" | tail -n 2 | sed "s/^/fuzz-$t: /"
  fi
done
exit $failed
