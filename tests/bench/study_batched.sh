#!/usr/bin/env bash
# Batched runs against one process per run: the two-link Monte Carlo of
# graphs/two_link/robustness.yaml, one case (hybrid), N samples (default 1000), made by the local
# executor (batch workers: plugins loaded once, no DDS participant) and by the process executor
# (one `servoflow run` per run, each with its DDS participant), both with --jobs 2 and no CSVs
# kept. Prints each wall time and whether the two summary.csv files are identical.
# Usage: tests/bench/study_batched.sh [build-dir] [samples] [first DDS domain]   (on a quiet machine)
set -euo pipefail
build=${1:-build}
samples=${2:-1000}
domain=${3:-227}
sf="$build/bin/servoflow"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

run() {  # executor, extra args...
  local executor=$1
  shift
  local t0 t1
  t0=$(date +%s%N)
  "$sf" experiment graphs/two_link/robustness.yaml --out "$tmp/$executor" --run hybrid --samples "$samples" \
    --recordings none --jobs 2 --no-progress --executor "$executor" "$@" >/dev/null 2>"$tmp/$executor.err" ||
    { cat "$tmp/$executor.err" >&2; exit 1; }
  t1=$(date +%s%N)
  local ms=$(((t1 - t0) / 1000000))
  echo "$executor: $samples runs in $((ms / 1000)).$(printf %03d $((ms % 1000))) s wall ($(tail -n 1 "$tmp/$executor.err"))"
}
run local
run process --domain "$domain"
if cmp -s "$tmp/local/summary.csv" "$tmp/process/summary.csv"; then
  echo "summary.csv: identical"
else
  echo "summary.csv: DIFFERENT"
  exit 1
fi
