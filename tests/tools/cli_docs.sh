#!/usr/bin/env bash
# docs/cli.md's generated part must be what the binary prints: fails with the difference and the
# command that fixes it.   cli_docs.sh SOURCE_DIR SERVOFLOW_BINARY
set -euo pipefail
src=$1 bin=$2
marker='<!-- generated: everything below is `servoflow --help-all`; tools/update_cli_docs.sh rewrites it -->'
expected=$(mktemp)
trap 'rm -f "$expected"' EXIT
{ printf '```text\n'; "$bin" --help-all; printf '```\n'; } > "$expected"
if ! awk -v m="$marker" 'found { print } $0 == m { found = 1; getline }' "$src/docs/cli.md" | diff -u - "$expected"; then
  echo "docs/cli.md is not what 'servoflow --help-all' prints: run tools/update_cli_docs.sh" >&2
  exit 1
fi
