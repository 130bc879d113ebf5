#!/usr/bin/env bash
# graphs/two_link/hybrid.yaml against the same model written as one hand-written loop
# (bench_two_link_monolithic), run alternately so that both see the same machine load. Prints
# each round, then the medians and the minima of the loop wall times (the graph's as `servoflow
# run` reports it) and their ratios; on a shared machine the minima are the least disturbed runs.
# With BEFORE_PLUGINS=dir (plugin libraries of another build, e.g. libservoflow_plant.so and
# libservoflow_dynamics.so of an older commit) each round also runs the graph on those, for a
# before/after comparison in one sitting.
# Usage: [BEFORE_PLUGINS=dir] tests/bench/two_link_vs_monolithic.sh [build-dir] [rounds] [domain]
set -euo pipefail
build=${1:-build}
rounds=${2:-9}
domain=${3:-221}
graph=graphs/two_link/hybrid.yaml

graph_wall() {  # prints the loop's wall time of one run; extra environment in "$@"
  env "$@" "$build/bin/servoflow" run "$graph" --domain "$domain" 2>&1 >/dev/null |
    sed -n 's/^run: .* simulated in \([0-9.]*\) s wall.*/\1/p'
}
median() { printf '%s\n' "$@" | sort -g | awk '{v[NR] = $1} END {print v[int((NR + 1) / 2)]}'; }
minimum() { printf '%s\n' "$@" | sort -g | head -1; }
summary() {  # label, monolithic walls..., --, graph walls...
  local label=$1 m g
  shift
  local -a mono=() graph=()
  while [ "$1" != "--" ]; do mono+=("$1"); shift; done
  shift
  graph=("$@")
  for stat in median minimum; do
    m=$($stat "${mono[@]}")
    g=$($stat "${graph[@]}")
    awk -v s="$stat" -v l="$label" -v m="$m" -v g="$g" \
      'BEGIN {printf "%-7s %-8s monolithic %.4f s, graph %.3f s, ratio %.2fx\n", s, l, m, g, g / m}'
  done
}

mono_walls=()
after_walls=()
before_walls=()
for ((k = 0; k < rounds; ++k)); do
  mono=$("$build/bin/bench_two_link_monolithic" | sed -n 's/.*wall \([0-9.]*\) s median.*/\1/p')
  after=$(graph_wall)
  line="round $k: monolithic $mono s, graph $after s"
  if [ -n "${BEFORE_PLUGINS:-}" ]; then
    before=$(graph_wall SERVOFLOW_PLUGIN_PATH="$BEFORE_PLUGINS")
    before_walls+=("$before")
    line+=", graph on $BEFORE_PLUGINS $before s"
  fi
  echo "$line"
  mono_walls+=("$mono")
  after_walls+=("$after")
done
echo "over $rounds rounds:"
summary "" "${mono_walls[@]}" -- "${after_walls[@]}"
if [ -n "${BEFORE_PLUGINS:-}" ]; then summary "(before)" "${mono_walls[@]}" -- "${before_walls[@]}"; fi
