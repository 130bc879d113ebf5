#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine (as root), builds servoflow and runs the default experiment:
# one DC motor under PID tracking a cosine profile, recorded to out/motor_pid/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
bash tools/build.sh
build/bin/servoflow run graphs/examples/motor_pid.yaml --record out/motor_pid
echo "recorded: $(ls out/motor_pid | tr '\n' ' ')"
