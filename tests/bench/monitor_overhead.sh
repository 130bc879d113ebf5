#!/usr/bin/env bash
# Do the monitoring tools slow the loop they watch? Runs graphs/examples/motor_pid.yaml in
# realtime (10 kHz plant, 1 kHz control) for 10 s alone, with `servoflow echo` on the 10 kHz
# plant state, and with `servoflow record --all` (each at its default nice 10 and at nice 0), and
# prints the run's deadline statistics.
# Usage: [RUN_ARGS=--fifo] tests/bench/monitor_overhead.sh [build-dir]   (run on a quiet machine)
set -euo pipefail
build=${1:-build}
sf="$build/bin/servoflow"
graph=graphs/examples/motor_pid.yaml
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

run_case() {  # name, domain, observer command...
  local name=$1 domain=$2
  shift 2
  local err="$tmp/run-$domain.err"
  # shellcheck disable=SC2086  # RUN_ARGS is a word list, e.g. RUN_ARGS=--fifo
  "$sf" run "$graph" --mode realtime --duration 10 --domain "$domain" ${RUN_ARGS:-} 2>"$err" &
  local runner=$!
  local observer=""
  if [ $# -gt 0 ]; then
    "$@" --domain "$domain" >/dev/null 2>&1 &
    observer=$!
  fi
  wait "$runner"
  [ -n "$observer" ] && kill "$observer" 2>/dev/null && wait "$observer" 2>/dev/null || true
  echo "== $name"
  grep -A3 "group" "$err" | sed 's/^/  /'
}

run_case alone 31
run_case "echo /motor/plant_state (10 kHz)" 32 "$sf" echo /motor/plant_state
run_case "echo at nice 0" 35 "$sf" echo /motor/plant_state --nice 0
run_case "record --all (6 topics, 240k samples)" 33 "$sf" record --all --out "$tmp/rec"
run_case "record --all at nice 0" 36 "$sf" record --all --out "$tmp/rec0" --nice 0
run_case "alone again" 34
