#!/usr/bin/env bash
# Rewrites the key table of docs/scenes.md from `shaker keys --markdown` (the one source of truth).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
shaker=${1:-"$here/build/shaker"}
doc="$here/docs/scenes.md"
marker='This table is printed by `shaker keys --markdown`; a test checks that it lists every key.'
head=$(awk -v m="$marker" '{print} index($0, m) {exit}' "$doc")
{ printf '%s\n\n' "$head"; "$shaker" keys --markdown; } > "$doc.tmp" && mv "$doc.tmp" "$doc"
