#!/usr/bin/env bash
# generate --faces 1000,300,100: on every asset three cages, each a valid cage of the finer one
# (check FINER COARSER) and so of the model; a failing level writes nothing; the report lists
# every level.
source "$(dirname "$0")/lib.sh"
ASSETS="$2"

fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

for model in "$ASSETS"/*; do
  name=$(basename "$model")
  out="$TMP/$name"
  mkdir -p "$out"
  expect 0 "$name: nested 1000,300,100" -- "$AUTOCAGE" generate "$model" -o "$out/cage.obj" \
    --faces 1000,300,100 --report "$out/report.json" || continue
  [ ! -e "$out/cage.obj" ] || fail "$name: cage.obj written beside the levels"
  finer="$model"
  for faces in 1000 300 100; do
    cage="$out/cage.$faces.obj"
    [ -s "$cage" ] || { fail "$name: no $cage"; continue; }
    got=$(grep -c '^f ' "$cage")
    [ "$got" -le "$faces" ] && [ "$got" -ge $((faces * 9 / 10)) ] || fail "$name: $faces-face level has $got faces"
    expect 0 "$name: check the $faces-face level around the finer one" -- "$AUTOCAGE" check "$finer" "$cage"
    finer="$cage"
  done
  # And so around the model.
  expect 0 "$name: check the coarsest level around the model" -- "$AUTOCAGE" check "$model" "$out/cage.100.obj"
  levels=$(python3 -c "
import json
r = json.load(open('$out/report.json'))
print(' '.join(f\"{l['level']}:{l['budget']}:{l['around']}:{l['check']['valid']}:{l['model']['faces']}\" for l in r['levels']))")
  f1000=$(grep -c '^f ' "$out/cage.1000.obj"); f300=$(grep -c '^f ' "$out/cage.300.obj")
  want="1:1000:model:True:$(python3 -c "import json; print(json.load(open('$out/report.json'))['levels'][0]['model']['faces'])") 2:300:level 1:True:$f1000 3:100:level 2:True:$f300"
  [ "$levels" = "$want" ] || fail "$name: report levels '$levels', expected '$want'"
done

# A level that fails its check: nothing written, one line saying which, exit 1. (The paper's
# collision rule does not keep the cage off the model.)
M="$ASSETS/hand.off"
expect 1 "failing level" -- "$AUTOCAGE" generate "$M" -o "$TMP/f.obj" --faces 300,100 --collision paper --report "$TMP/f.json"
ls "$TMP"/f.*obj >/dev/null 2>&1 && fail "a failed nested run wrote a cage: $(ls "$TMP"/f.*obj)"
[ "$(grep -c '^error: ' "$TMP/err")" -eq 1 ] || fail "failing level: not one error line"
grep -q "^error: $TMP/f.300.obj: not written, the cage is not valid around the model: .* (no level written)$" "$TMP/err" ||
  fail "failing level message: $(grep '^error' "$TMP/err")"
got=$(python3 -c "import json; print([l['check']['valid'] for l in json.load(open('$TMP/f.json'))['levels']])")
[ "$got" = "[False]" ] || fail "failing level report: $got"

# Budgets: strictly decreasing, none 0, each in the option's range.
for bad in 100,300 300,300 300,0 300, ,300 300,abc 300,-5; do
  expect_error "--faces $bad" "faces" -- "$AUTOCAGE" generate "$M" -o "$TMP/b.obj" --faces "$bad"
done
ls "$TMP"/b.*obj >/dev/null 2>&1 && fail "a refused budget list wrote a cage"

# One budget is the plain run: the same cage as before, under the name given.
expect 0 "one budget" -- "$AUTOCAGE" generate "$M" -o "$TMP/one.obj" --faces 300
expect 0 "two levels" -- "$AUTOCAGE" generate "$M" -o "$TMP/two.obj" --faces 300,100
cmp -s "$TMP/one.obj" "$TMP/two.300.obj" || fail "the finest level is not the plain run's cage"

finish
