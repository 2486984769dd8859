#!/usr/bin/env bash
# The README's main-job command: installs what is needed, builds, and runs the
# most end-to-end job seamtrack has on the default config.
set -euo pipefail
cd "$(dirname "$0")/../.."

bash tools/setup/install-deps.sh

BUILD_DIR=${BUILD_DIR:-build-release}
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSEAMTRACK_TESTS=OFF
cmake --build "$BUILD_DIR" -j "$(nproc)"

exec bash tools/setup/run-main-job.sh "$BUILD_DIR"
