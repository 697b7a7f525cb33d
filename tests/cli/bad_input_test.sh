#!/usr/bin/env bash
# Malformed files and options: exit 2 with a one-line error, and an existing output untouched.
source "$(dirname "$0")/lib.sh"
ASSETS="$2"
OUT="$TMP/existing.obj"
printf 'keep me\n' >"$OUT"
cp "$OUT" "$TMP/expected"

bad() {  # bad NAME CONTENT: a malformed model file
  printf "$2" >"$TMP/$1"
}
bad empty.obj ''
bad garbage.off '\x01\x02\xff\xfe garbage'
bad truncated.off 'OFF\n4 4 0\n0 0 0\n1 0 0\n'
bad lying.off 'OFF\n99999999 99999999 0\n0 0 0\n'
bad negative.off 'OFF\n-3 1 0\n'
bad nan.obj 'v 0 0 0\nv 1 0 nan\nv 0 1 0\nf 1 2 3\n'
bad inf.off 'OFF\n3 1 0\n0 0 0\n1 0 inf\n0 1 0\n3 0 1 2\n'
bad range.obj 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n'
bad negidx.off 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n'
bad twoverts.obj 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n'
bad points.obj 'v 0 0 0\nv 1 0 0\nv 0 1 0\n'
bad degenerate.obj 'v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n'
bad short.stl 'solid x\nfacet normal 0 0 1\n'
bad binary.stl '01234567890123456789012345678901234567890123456789012345678901234567890123456789\xff\xff\xff\x7f'
bad unknown.xyz '0 0 0\n'
bad twice.obj 'v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4 1 2 3 4\n'
bad twice.off 'OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n8 0 1 2 3 0 1 2 3\n'
mkdir -p "$TMP/dir.obj"

for f in empty.obj garbage.off truncated.off lying.off negative.off nan.obj inf.off range.obj \
         negidx.off twoverts.obj points.obj degenerate.obj short.stl binary.stl unknown.xyz dir.obj \
         twice.obj twice.off; do
  expect_error "malformed $f" "$f" -- "$AUTOCAGE" generate "$TMP/$f" -o "$OUT"
  [ "$(wc -l <"$TMP/err")" -eq 1 ] || { echo "FAIL: $f: more than one line on stderr"; failures=$((failures+1)); }
done
expect_error "missing model" "nothere.obj" -- "$AUTOCAGE" generate "$TMP/nothere.obj" -o "$OUT"
cmp -s "$OUT" "$TMP/expected" || { echo "FAIL: an existing output was changed"; failures=$((failures+1)); }

# Options.
M="$ASSETS/bunny.obj"
expect_error "negative step" "step" -- "$AUTOCAGE" generate "$M" -o "$OUT" --step -0.1
expect_error "zero faces is allowed but negative is not" "faces" -- "$AUTOCAGE" generate "$M" -o "$OUT" --faces -3
expect_error "unknown split plan" "split" -- "$AUTOCAGE" generate "$M" -o "$OUT" --split w,q
expect_error "unknown option" "unknown option" -- "$AUTOCAGE" generate "$M" -o "$OUT" --frobnicate 3
expect_error "missing -o" "-o" -- "$AUTOCAGE" generate "$M"
expect_error "bad output extension" "extension" -- "$AUTOCAGE" generate "$M" -o "$TMP/cage.xyz" --max-iter 1 --no-check
printf '{"step": 0.01,,}' >"$TMP/broken.json"
expect_error "broken JSON parameters" "broken.json" -- "$AUTOCAGE" generate "$M" -o "$OUT" --params "$TMP/broken.json"
printf '{"step": "fast"}' >"$TMP/badvalue.json"
expect_error "bad JSON value" "badvalue.json" -- "$AUTOCAGE" generate "$M" -o "$OUT" --params "$TMP/badvalue.json"
cmp -s "$OUT" "$TMP/expected" || { echo "FAIL: an existing output was changed"; failures=$((failures+1)); }

# A missing output folder is a clear error (exit 1: the input was fine), not a crash.
expect 1 "missing output folder" -- "$AUTOCAGE" generate "$M" -o "$TMP/no/such/dir/cage.obj" --max-iter 2 --target-edge 0.2
grep -q "^error: .*no/such/dir" "$TMP/err" || { echo "FAIL: missing folder message: $(cat "$TMP/err")"; failures=$((failures+1)); }
finish
