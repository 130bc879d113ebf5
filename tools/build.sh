#!/usr/bin/env bash
# Configures and builds servoflow (Release with debug info) into build/. Incremental.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${SERVOFLOW_JOBS:-$(nproc)}
if [ ! -f build/build.ninja ]; then
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSERVOFLOW_FUZZ=ON
fi
cmake --build build -j "$jobs"
