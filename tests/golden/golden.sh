#!/usr/bin/env bash
# Golden regressions (docs/replay.md#golden-regressions): the papers' main runs, decimated, kept
# in tests/golden/NAME/, rerun and compared with `servoflow compare --subset` within the stated
# tolerances, so numeric drift in a component fails CI with the topic and time where it started.
#   tests/golden/golden.sh check NAME [SERVOFLOW] [DOMAIN]   rerun NAME, compare (a ctest)
#   tests/golden/golden.sh update [NAME...]                    regenerate (default: all), build/bin/servoflow
#   tests/golden/golden.sh list
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)

# NAME | graph and options | kept every this many ns (a multiple of every recorded rate's period)
runs() {
  cat <<'EOF'
motor_pid|graphs/examples/motor_pid.yaml|50000000
two_link_hybrid|graphs/two_link/hybrid.yaml|20000000
icasbot_eq19|graphs/icasbot/parabola.yaml --variant eq19|100000000
EOF
}

# The same build reproduces every run bit for bit (measured: compare's largest difference is 0).
# These allow for another compiler, libm or CPU (last-bit differences in sin, exp, fused
# multiply-adds), amplified along the run; docs/replay.md says how they were chosen. Encoder
# counts are integers: any difference there is a real change (a count that flipped).
tolerances=(--tol '*=1e-9,1e-9' --tol 'encoder_counts=0')

spec_of() {
  local line
  line=$(runs | awk -F'|' -v n="$1" '$1 == n')
  if [ -z "$line" ]; then
    echo "golden.sh: no golden run '$1'; runs: $(runs | cut -d'|' -f1 | tr '\n' ' ')" >&2
    exit 2
  fi
  echo "$line"
}

# Keeps the header and the rows whose stamp (exact decimal seconds) is a multiple of $2 ns.
decimate() {
  awk -F, -v every="$2" 'NR == 1 { print; next } {
    split($1, p, "."); ns = p[1] * 1000000000 + substr(p[2] "000000000", 1, 9)
    if (ns % every == 0) print }' "$1"
}

record() {  # NAME SERVOFLOW DOMAIN OUT
  local spec graph
  spec=$(spec_of "$1")
  graph=$(echo "$spec" | cut -d'|' -f2)
  # shellcheck disable=SC2086  # the graph field holds the graph file and its options
  "$2" run $graph --domain "$3" --record "$4" --no-progress
}

case "${1:-}" in
  list) runs | cut -d'|' -f1 ;;
  check)
    name=${2:?usage: golden.sh check NAME [SERVOFLOW] [DOMAIN]}
    bin=${3:-$root/build/bin/servoflow}
    domain=${4:-157}
    spec_of "$name" >/dev/null
    out=$(mktemp -d "${TMPDIR:-/tmp}/servoflow_golden_${name}_XXXXXX")
    trap 'rm -rf "$out"' EXIT
    cd "$root"
    record "$name" "$bin" "$domain" "$out/run" 2>"$out/run.log" || { cat "$out/run.log" >&2; exit 1; }
    "$bin" compare "tests/golden/$name" "$out/run" --subset --quiet "${tolerances[@]}"
    ;;
  update)
    shift
    bin=$root/build/bin/servoflow
    names=("$@")
    [ ${#names[@]} -gt 0 ] || mapfile -t names < <(runs | cut -d'|' -f1)
    cd "$root"
    for name in "${names[@]}"; do
      every=$(spec_of "$name" | cut -d'|' -f3)
      tmp=$(mktemp -d)
      record "$name" "$bin" 157 "$tmp/run" 2>/dev/null
      rm -rf "tests/golden/$name"
      mkdir -p "tests/golden/$name"
      for f in "$tmp"/run/*.csv; do decimate "$f" "$every" > "tests/golden/$name/$(basename "$f")"; done
      # run.yaml without what changes from build to build: replay and compare read graph_file and resolved.
      grep -v -E '^(command_line|git_revision|servoflow_version):' "$tmp/run/run.yaml" > "tests/golden/$name/run.yaml"
      rm -rf "$tmp"
      echo "tests/golden/$name: $(du -sk "tests/golden/$name" | cut -f1) KB, every $((every / 1000000)) ms"
    done
    ;;
  *) sed -n '2,7p' "$0" >&2; exit 2 ;;
esac
