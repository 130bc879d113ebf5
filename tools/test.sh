#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine (as root), builds servoflow and runs the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
bash tools/build.sh
cd build
ctest --output-on-failure -j "$(nproc)" --timeout 300
