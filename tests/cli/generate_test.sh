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
# Every stage of the run is in the report, in pipeline order, with its time and what it made.
stage_list() {
  python3 -c "import json; print(' '.join(s['name'] for s in json.load(open('$1'))['stages'] if s['seconds'] >= 0 and s['faces'] > 0))"
}
# With --faces the shell itself is decimated (--decimation auto is model); --decimation hull
# contracts a net from the shell first.
expect 0 "generate the cow at 300 faces with a report" -- "$AUTOCAGE" generate "$ASSETS/cow.off" -o "$TMP/c.obj" --faces 300 --report "$TMP/stages.json" -v
got=$(stage_list "$TMP/stages.json")
[ "$got" = "model bv tree hull shell decimate flip settle cage" ] || { echo "FAIL: stages with --faces: $got"; failures=$((failures+1)); }
for stage in model bv tree hull shell decimate flip settle cage; do
  grep -q "^$stage: .*([0-9.]* s[):]" "$TMP/err" || { echo "FAIL: no '$stage' line from generate"; failures=$((failures+1)); }
done
grep -q "^  decimate: " "$TMP/err" || { echo "FAIL: -v printed no decimate step"; failures=$((failures+1)); }
expect 0 "generate the cow at 300 faces by the hull decimation with a report" -- "$AUTOCAGE" generate "$ASSETS/cow.off" -o "$TMP/c3.obj" --faces 300 --decimation hull --report "$TMP/stages3.json"
got=$(stage_list "$TMP/stages3.json")
[ "$got" = "model bv tree hull shell net contract decimate flip settle cage" ] || { echo "FAIL: stages with --faces --decimation hull: $got"; failures=$((failures+1)); }
for stage in net contract; do
  grep -q "^$stage: .*([0-9.]* s[):]" "$TMP/err" || { echo "FAIL: no '$stage' line from generate --decimation hull"; failures=$((failures+1)); }
done
expect 0 "generate the cow by the paper's method with a report" -- "$AUTOCAGE" generate "$ASSETS/cow.off" -o "$TMP/c2.obj" --report "$TMP/stages2.json" --target-edge 0.1
got=$(stage_list "$TMP/stages2.json")
[ "$got" = "model bv tree hull net contract cage" ] || { echo "FAIL: stages without --faces: $got"; failures=$((failures+1)); }

# render shows the last state of any stage of the run: the shell's cells, the cage as the
# decimation, the flips and the settle left it, each a different picture.
for stage in shell decimate flip settle; do
  expect 0 "render --stage $stage" -- "$AUTOCAGE" render "$ASSETS/cow.off" --faces 300 --stage "$stage" --size 320x240 -o "$TMP/$stage.png"
done
for a in shell decimate flip settle; do
  for b in shell decimate flip settle; do
    if [ "$a" \< "$b" ] && cmp -s "$TMP/$a.png" "$TMP/$b.png"; then
      echo "FAIL: render --stage $a and $b gave the same picture"; failures=$((failures+1))
    fi
  done
done
expect_error "render --stage shell without a budget" "has no shell stage" -- "$AUTOCAGE" render "$ASSETS/cow.off" --stage shell -o "$TMP/x.png"

finish
