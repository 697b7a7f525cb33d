#!/usr/bin/env bash
# Builds the mesh-reader and parameter-parser fuzz targets with clang (libFuzzer + ASan + UBSan) into build-fuzz/ (or
# $FUZZ_BUILD_DIR) and runs each for ${FUZZ_SECONDS:-60} seconds, starting from the seed corpus in
# tests/fuzz/corpus/<format>/. New inputs go to build-fuzz/corpus/<format>/ (the repository's
# corpus is only read) and crashes to build-fuzz/findings/<format>/.
# Usage: scripts/fuzz.sh [obj] [off] [stl] [ply] [gltf] [glb] [params]   (default: all seven)
# Needs clang (apt-get install clang) beside the project's own packages (scripts/deps.sh); the
# fuzz build links the same Debian libraries, libtinygltf included.
# Exits 1 if any target found a crash, leak, timeout or out-of-memory.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${FUZZ_BUILD_DIR:-$ROOT/build-fuzz}"
SECONDS_EACH="${FUZZ_SECONDS:-60}"
JOBS="${JOBS:-2}"
FORMATS=("$@")
[ ${#FORMATS[@]} -eq 0 ] && FORMATS=(obj off stl ply gltf glb params)

cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DAUTOCAGE_BUILD_FUZZ=ON \
  -DAUTOCAGE_BUILD_TESTS=ON -DAUTOCAGE_BUILD_BENCH=OFF -DAUTOCAGE_BUILD_VIEWER=OFF >/dev/null
TARGETS=()
for f in "${FORMATS[@]}"; do TARGETS+=("fuzz_$f"); done
cmake --build "$BUILD_DIR" -j "$JOBS" --target "${TARGETS[@]}"

export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
status=0
for f in "${FORMATS[@]}"; do
  corpus="$BUILD_DIR/corpus/$f"
  findings="$BUILD_DIR/findings/$f"
  log="$BUILD_DIR/fuzz_$f.log"
  mkdir -p "$corpus" "$findings"
  dict=()
  [ -f "$ROOT/tests/fuzz/$f.dict" ] && dict=(-dict="$ROOT/tests/fuzz/$f.dict")
  echo "== fuzz_$f for ${SECONDS_EACH}s (log: $log)"
  # -timeout: one input taking 10 s is a hang; -rss_limit_mb: a lying count must not blow memory.
  if "$BUILD_DIR/bin/fuzz_$f" "${dict[@]}" -max_total_time="$SECONDS_EACH" -timeout=10 \
      -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1 -artifact_prefix="$findings/" \
      "$corpus" "$ROOT/tests/fuzz/corpus/$f" >"$log" 2>&1; then
    result=ok
  else
    result="FAILED (see $log and $findings/)"
    status=1
  fi
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 || true)
  echo "   fuzz_$f: $result, $runs executions, $cov, corpus $(ls "$corpus" | wc -l) files"
done
exit $status
