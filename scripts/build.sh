#!/usr/bin/env bash
# Configures and builds autocage with a preset of CMakePresets.json: PRESET=release (the default,
# into build/), asan (build-asan/) or bench (build-bench/). BUILD_DIR builds elsewhere, BUILD_TYPE
# replaces the preset's build type, JOBS the parallel jobs; extra arguments go to cmake. Compiles
# through ccache when it is installed.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PRESET="${PRESET:-release}"
JOBS="${JOBS:-$(nproc)}"
args=(--preset "$PRESET")
if [ -n "${BUILD_DIR:-}" ]; then args+=(-B "$BUILD_DIR"); fi
if [ -n "${BUILD_TYPE:-}" ]; then args+=(-DCMAKE_BUILD_TYPE="$BUILD_TYPE"); fi
launcher="$(command -v ccache || true)"
args+=(-DCMAKE_C_COMPILER_LAUNCHER="$launcher" -DCMAKE_CXX_COMPILER_LAUNCHER="$launcher")
cd "$ROOT"
cmake "${args[@]}" "$@" >/dev/null
if [ -n "${BUILD_DIR:-}" ]; then
  cmake --build "$BUILD_DIR" -j "$JOBS"
else
  cmake --build --preset "$PRESET" -j "$JOBS"
fi
