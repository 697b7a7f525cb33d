#!/usr/bin/env bash
# generate writes a valid cage that check accepts; --faces is honoured; help and usage work.
source "$(dirname "$0")/lib.sh"
ASSETS="$2"

expect 0 "help" -- "$AUTOCAGE" --help
expect 0 "generate help" -- "$AUTOCAGE" generate --help
grep -q -- "--clearance" "$TMP/out" || { echo "FAIL: generate --help lacks --clearance"; failures=$((failures+1)); }
expect 2 "no command" -- "$AUTOCAGE"

expect 0 "generate bunny" -- "$AUTOCAGE" generate "$ASSETS/bunny.obj" -o "$TMP/cage.obj" --report "$TMP/report.json"
[ -s "$TMP/cage.obj" ] || { echo "FAIL: no cage written"; failures=$((failures+1)); }
grep -q '"record"' "$TMP/report.json" || { echo "FAIL: report lacks the energy record"; failures=$((failures+1)); }
expect 0 "check the bunny's cage" -- "$AUTOCAGE" check "$ASSETS/bunny.obj" "$TMP/cage.obj"

expect 0 "generate mushroom (open) at 300 faces" -- "$AUTOCAGE" generate "$ASSETS/mushroom.off" -o "$TMP/m.off" --faces 300
expect 0 "check mushroom's cage as JSON" -- "$AUTOCAGE" check "$ASSETS/mushroom.off" "$TMP/m.off" --json
faces=$(python3 -c "import json,sys; print(json.load(open('$TMP/out'))['measures']['faces'])")
if [ "$faces" -lt 270 ] || [ "$faces" -gt 330 ]; then
  echo "FAIL: --faces 300 gave $faces faces"; failures=$((failures+1))
fi

# The distances to the model are measured on request only; validity is decided either way.
expect 0 "generate mushroom without distances" -- "$AUTOCAGE" generate "$ASSETS/mushroom.off" -o "$TMP/m2.off" --faces 300 --report "$TMP/r.json"
grep -q "^check: valid;" "$TMP/err" || { echo "FAIL: no validity line"; failures=$((failures+1)); }
grep -q "Hausdorff" "$TMP/err" && { echo "FAIL: Hausdorff printed without --measure"; failures=$((failures+1)); }
measured=$(python3 -c "import json; m=json.load(open('$TMP/r.json'))['check']['measures']; print(m['hausdorff_cage_to_model'], m['hull_volume_ratio'] is not None)")
[ "$measured" = "None True" ] || { echo "FAIL: report without --measure: $measured"; failures=$((failures+1)); }
expect 0 "generate mushroom with distances" -- "$AUTOCAGE" generate "$ASSETS/mushroom.off" -o "$TMP/m3.off" --faces 300 --measure --report "$TMP/r.json"
grep -q "^check: valid; .*Hausdorff 0\.[0-9]" "$TMP/err" || { echo "FAIL: no Hausdorff with --measure: $(grep check: "$TMP/err")"; failures=$((failures+1)); }
measured=$(python3 -c "import json; print(json.load(open('$TMP/r.json'))['check']['measures']['hausdorff_cage_to_model'] > 0)")
[ "$measured" = "True" ] || { echo "FAIL: report with --measure lacks the Hausdorff distance"; failures=$((failures+1)); }
cmp -s "$TMP/m2.off" "$TMP/m3.off" || { echo "FAIL: --measure changed the cage"; failures=$((failures+1)); }

# The paper's collision rule is selectable.
expect 0 "paper collision" -- "$AUTOCAGE" generate "$ASSETS/bunny.obj" -o "$TMP/p.obj" --collision paper --no-check --target-edge 0.1
finish
