#!/usr/bin/env bash
# Rewrites docs/blocks.md (every registered block's ports and parameters) from
# `servoflow plugins --markdown`; tests/tools/blocks_docs.sh (a ctest) fails when they disagree.
#   tools/update_blocks_docs.sh [build/bin/servoflow]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/bin/servoflow}
"$bin" plugins --markdown > docs/blocks.md.tmp
mv docs/blocks.md.tmp docs/blocks.md
