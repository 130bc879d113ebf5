#!/usr/bin/env bash
# Rewrites the generated part of docs/cli.md (every verb's options) from `servoflow --help-all`.
# tests/tools/cli_docs.sh (a ctest) fails when docs/cli.md and the binary disagree.
#   tools/update_cli_docs.sh [build/bin/servoflow]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/bin/servoflow}
doc=docs/cli.md
marker='<!-- generated: everything below is `servoflow --help-all`; tools/update_cli_docs.sh rewrites it -->'
head=$(awk -v m="$marker" '$0 == m { exit } { print }' "$doc")
{
  printf '%s\n%s\n\n```text\n' "$head" "$marker"
  "$bin" --help-all
  printf '```\n'
} > "$doc.tmp"
mv "$doc.tmp" "$doc"
