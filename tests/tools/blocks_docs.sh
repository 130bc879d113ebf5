#!/usr/bin/env bash
# docs/blocks.md must be what `servoflow plugins --markdown` prints: fails with the difference and
# the command that fixes it.   blocks_docs.sh SOURCE_DIR SERVOFLOW_BINARY
set -euo pipefail
src=$1 bin=$2
if ! "$bin" plugins --markdown | diff -u "$src/docs/blocks.md" -; then
  echo "docs/blocks.md is not what 'servoflow plugins --markdown' prints: run tools/update_blocks_docs.sh" >&2
  exit 1
fi
