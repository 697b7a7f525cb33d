#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test through ctest.
# SANITIZE=1 builds into build-asan/ with ASan and UBSan and runs the same suite there.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$ROOT/scripts/deps.sh"
if [ "${SANITIZE:-0}" = "1" ]; then
  export BUILD_DIR="${BUILD_DIR:-$ROOT/build-asan}"
  export BUILD_TYPE=RelWithDebInfo
  "$ROOT/scripts/build.sh" -DAUTOCAGE_SANITIZE=ON -DAUTOCAGE_BUILD_BENCH=OFF
  export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1}"
  export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
else
  export BUILD_DIR="${BUILD_DIR:-$ROOT/build}"
  "$ROOT/scripts/build.sh"
fi
cd "$BUILD_DIR"
ctest --output-on-failure -j "${JOBS:-$(nproc)}" "$@"
