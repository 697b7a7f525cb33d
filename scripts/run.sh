#!/usr/bin/env bash
# Installs what is missing, builds, and opens the viewer on the default model. With no display it
# runs the pipeline headless instead and says where the cage and the pictures went.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$ROOT/scripts/deps.sh"
"$ROOT/scripts/build.sh"
BIN="${BUILD_DIR:-$ROOT/build}/bin"
MODEL="${1:-$ROOT/assets/bunny.obj}"
if [ -n "${DISPLAY:-}" ] && [ -x "$BIN/autocage-viewer" ]; then
  exec "$BIN/autocage-viewer" "$MODEL"
fi
OUT="$ROOT/out"
mkdir -p "$OUT"
echo "No display: running headless."
"$BIN/autocage" generate "$MODEL" -o "$OUT/cage.obj" --report "$OUT/report.json"
for stage in tree hull cage; do
  "$BIN/autocage" render "$MODEL" --stage "$stage" --size 800x600 -o "$OUT/$stage.png"
done
echo "Output written to $OUT: cage.obj, report.json, tree.png, hull.png, cage.png"
