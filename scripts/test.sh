#!/usr/bin/env bash
# Installs what is missing, builds (the release preset, into build/ or $BUILD_DIR), and runs every
# test through ctest. SANITIZE=1 uses the asan preset instead: ASan and UBSan, into build-asan/.
# Extra arguments go to ctest.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$ROOT/scripts/deps.sh"
if [ "${SANITIZE:-0}" = "1" ]; then
  export PRESET=asan
  export BUILD_DIR="${BUILD_DIR:-$ROOT/build-asan}"
  export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1}"
  export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
else
  export PRESET=release
  export BUILD_DIR="${BUILD_DIR:-$ROOT/build}"
fi
"$ROOT/scripts/build.sh"
cd "$BUILD_DIR"
ctest --output-on-failure -j "${JOBS:-$(nproc)}" "$@"
