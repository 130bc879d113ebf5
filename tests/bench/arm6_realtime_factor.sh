#!/usr/bin/env bash
# Real-time factor of graphs/arm6/joint_tracking.yaml (six joints, 1 kHz control, plant.chain at
# a fixed RK4 step) for a few plant steps, rounds interleaved so each step sees the same machine
# load; prints every round and the median and maximum factor per step (`servoflow run`'s report,
# no recording). Measured, never asserted.
# Usage: tests/bench/arm6_realtime_factor.sh [build-dir] [rounds] [domain]
set -euo pipefail
build=${1:-build}
rounds=${2:-7}
domain=${3:-195}
graph=graphs/arm6/joint_tracking.yaml
steps=(1e-3 5e-4 2.5e-4 1e-4)

factor() {  # the run's real-time factor at plant step $1
  "$build/bin/servoflow" run "$graph" --set plant.integration_step="$1" --domain "$domain" --no-progress 2>&1 >/dev/null |
    sed -n 's/^run: .*(\([0-9.]*\)x real time).*/\1/p'
}
declare -A all
for ((r = 1; r <= rounds; ++r)); do
  line="round $r:"
  for h in "${steps[@]}"; do
    f=$(factor "$h")
    all[$h]+="$f "
    line+="  h=$h ${f}x"
  done
  echo "$line"
done
for h in "${steps[@]}"; do
  read -r -a v <<<"${all[$h]}"
  sorted=$(printf '%s\n' "${v[@]}" | sort -g)
  median=$(echo "$sorted" | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}')
  echo "plant step $h s: median ${median}x real time, best $(echo "$sorted" | tail -1)x"
done
