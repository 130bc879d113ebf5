#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine (as root), builds servoflow and runs the default experiment:
# the two-link paper's ablation study (table + figures in out/two_link_ablation/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
bash tools/build.sh
build/bin/servoflow experiment graphs/two_link/ablation.yaml --out out/two_link_ablation
echo "table and figures: out/two_link_ablation/summary.md"
