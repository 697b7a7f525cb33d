#!/usr/bin/env bash
# generate on several models: one cage per model in the folder, one JSON line per model, the batch
# going on past a bad or missing file, a crash and a hang; --jobs 2 makes the --jobs 1 cages.
source "$(dirname "$0")/lib.sh"
ASSETS="$2"

fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
# field FILE.jsonl N KEY: the KEY of line N (from 1), as Python prints it.
field() { python3 -c "import json; print(json.loads(open('$1').read().splitlines()[$2 - 1])['$3'])"; }

printf 'not a mesh\n' >"$TMP/garbage.obj"
# A stray vertex that no face uses: not part of the surface, ignored by the cage and its check.
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\nv 3 3 3\n' >"$TMP/stray.obj"
printf 'f 1 3 4\nf 1 4 2\nf 5 6 8\nf 5 8 7\nf 1 2 6\nf 1 6 5\nf 3 7 8\nf 3 8 4\nf 1 5 7\nf 1 7 3\nf 2 4 8\nf 2 8 6\n' >>"$TMP/stray.obj"

# Two good models (one with a stray vertex), a bad file and a missing file.
expect 1 "batch with failures" -- "$AUTOCAGE" generate "$ASSETS/hand.off" "$TMP/garbage.obj" "$TMP/stray.obj" \
  "$TMP/missing.off" -o "$TMP/cages/" --faces 300 --report "$TMP/b.jsonl"
grep -q "^batch: 4 models, 2 ok, 0 invalid, 2 refused, 0 crashed" "$TMP/err" || fail "no summary line: $(tail -1 "$TMP/err")"
[ -s "$TMP/cages/hand.obj" ] || fail "no cage for the good model"
[ "$(ls -A "$TMP/cages" | tr '\n' ' ')" = "hand.obj stray.obj " ] ||
  fail "the folder holds other than the good cages: $(ls -A "$TMP/cages")"
expect 0 "the batch's cage is valid" -- "$AUTOCAGE" check "$ASSETS/hand.off" "$TMP/cages/hand.obj"
[ "$(wc -l <"$TMP/b.jsonl")" -eq 4 ] || fail "not one line per model"
statuses=$(python3 -c "import json; print(' '.join(json.loads(l)['status'] for l in open('$TMP/b.jsonl')))")
[ "$statuses" = "ok refused ok refused" ] || fail "statuses: $statuses"
python3 - "$TMP/b.jsonl" "$ASSETS/hand.off" "$TMP" <<'PY' || fail "the lines' fields"
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
ok, garbage, stray, missing = lines
assert ok["path"] == sys.argv[2] and ok["reason"] is None, ok
assert ok["output"] == sys.argv[3] + "/cages/hand.obj" and ok["model_faces"] == 2390, ok
assert 0 < ok["faces"] <= 300 and ok["measures"]["valid"] is True, ok
assert 0 < ok["measures"]["hull_volume_ratio"] < 1.5 and ok["measures"]["min_angle_deg"] > 0, ok
assert ok["seconds"] > 0 and ok["cpu_seconds"] > 0 and ok["peak_memory_mb"] > 0, ok
assert garbage["output"] is None and "garbage.obj" in garbage["reason"], garbage
assert stray["output"] == sys.argv[3] + "/cages/stray.obj" and stray["reason"] is None, stray
assert stray["measures"]["valid"] is True and stray["model_faces"] == 12, stray
assert "missing.off" in missing["reason"] and "does not exist" in missing["reason"], missing
for l in lines:
    assert list(l)[:3] == ["path", "status", "reason"], l
PY

# --jobs 2 gives the cages of --jobs 1, and --list reads the models (comments and blank lines
# skipped); every model ok is exit 0.
printf '# the assets\n%s\n\n%s\n  %s  \n%s\n' "$ASSETS/cow.off" "$ASSETS/bunny.obj" "$ASSETS/knot.off" \
  "$ASSETS/mushroom.off" >"$TMP/list.txt"
expect 0 "--jobs 1" -- "$AUTOCAGE" generate --list "$TMP/list.txt" -o "$TMP/j1" --faces 300 --report "$TMP/j1.jsonl"
expect 0 "--jobs 2" -- "$AUTOCAGE" generate --list "$TMP/list.txt" -o "$TMP/j2" --faces 300 --jobs 2 --report "$TMP/j2.jsonl"
for name in cow bunny knot mushroom; do
  [ -s "$TMP/j1/$name.obj" ] || fail "--list: no $name.obj"
  cmp -s "$TMP/j1/$name.obj" "$TMP/j2/$name.obj" || fail "--jobs 2 made another $name cage"
done
paths=$(python3 -c "import json; print(' '.join(json.loads(l)['path'].rsplit('/', 1)[1] for l in open('$TMP/j2.jsonl')))")
[ "$paths" = "cow.off bunny.obj knot.off mushroom.off" ] || fail "--jobs 2 lines not in the list's order: $paths"
# The cages of a batch are those of one model at a time.
expect 0 "one model alone" -- "$AUTOCAGE" generate "$ASSETS/knot.off" -o "$TMP/knot.obj" --faces 300
cmp -s "$TMP/knot.obj" "$TMP/j1/knot.obj" || fail "the batch's knot is not generate's"

# Nested cages in a batch: NAME.300.obj and NAME.100.obj, and the lines list both levels.
expect 0 "nested batch" -- "$AUTOCAGE" generate "$ASSETS/hand.off" "$ASSETS/cow.off" -o "$TMP/n/" \
  --faces 300,100 --jobs 2 --report "$TMP/n.jsonl"
[ "$(ls "$TMP/n" | tr '\n' ' ')" = "cow.100.obj cow.300.obj hand.100.obj hand.300.obj " ] || fail "nested batch files: $(ls "$TMP/n")"
got=$(python3 -c "import json; l = json.loads(open('$TMP/n.jsonl').readline()); print(len(l['faces']), len(l['measures']), len(l['output']))")
[ "$got" = "2 2 2" ] || fail "nested batch line: $got"

# A crash and a hang in one model each stop only that model. Each is made to the child that works
# on it (SIGSEGV, SIGSTOP) while it loads a large model: 64 bunnies.
awk 'BEGIN { nv = 0; nf = 0 }
     $1 == "v" { x[nv] = $2; y[nv] = $3; z[nv] = $4; nv++ }
     $1 == "f" { f[nf] = $2 " " $3 " " $4; nf++ }
     END {
       for (i = 0; i < 4; i++) for (j = 0; j < 4; j++) for (k = 0; k < 4; k++)
         for (v = 0; v < nv; v++) print "v", x[v] + 12 * i, y[v] + 12 * j, z[v] + 12 * k
       for (c = 0; c < 64; c++)
         for (t = 0; t < nf; t++) { split(f[t], a, " "); print "f", a[1] + c * nv, a[2] + c * nv, a[3] + c * nv }
     }' "$ASSETS/bunny.obj" >"$TMP/crash.obj"
cp "$TMP/crash.obj" "$TMP/hang.obj"
"$AUTOCAGE" generate "$TMP/crash.obj" "$TMP/hang.obj" "$ASSETS/hand.off" -o "$TMP/c/" --faces 300 \
  --timeout 20 --report "$TMP/c.jsonl" 2>"$TMP/c.err" &
batch=$!
# child NAME: the batch's child process that makes c/NAME.obj, once it runs its own arguments
# (a child stopped before it starts would hold the parent in posix_spawn).
child() {
  local c
  for _ in $(seq 2000); do
    for c in $(cat /proc/"$batch"/task/*/children 2>/dev/null); do
      tr '\0' ' ' <"/proc/$c/cmdline" 2>/dev/null | grep -q -- "-o $TMP/c/$1.obj " && { echo "$c"; return; }
    done
    sleep 0.005
  done
}
first=$(child crash) && kill -SEGV "$first"
second=$(child hang) && kill -STOP "$second"
wait "$batch"
code=$?
[ "$code" -eq 1 ] || fail "crash and hang: exit $code"
statuses=$(python3 -c "import json; print('|'.join(json.loads(l)['status'] + ':' + str(json.loads(l)['reason']) for l in open('$TMP/c.jsonl')))")
# Under the sanitizers the SIGSEGV may reach AddressSanitizer's handler, which aborts.
case "$statuses" in
  "crashed:killed by signal 11 (Segmentation fault)|crashed:timed out after 20 s|ok:None") ;;
  "crashed:killed by signal 6 (Aborted)|crashed:timed out after 20 s|ok:None") ;;
  *) fail "crash and hang: $statuses" ;;
esac
[ "$(ls -A "$TMP/c")" = "hand.obj" ] || fail "crash and hang left: $(ls -A "$TMP/c")"

# Usage: exit 2 before any model runs.
mkdir -p "$TMP/a" "$TMP/b"
cp "$ASSETS/hand.off" "$TMP/a/x.off"
cp "$ASSETS/hand.off" "$TMP/b/x.off"
expect_error "two models, one cage name" "would both write" -- "$AUTOCAGE" generate "$TMP/a/x.off" "$TMP/b/x.off" -o "$TMP/u/"
[ ! -e "$TMP/u" ] || fail "a refused batch made its folder"
touch "$TMP/file"
expect_error "-o a file" "folder" -- "$AUTOCAGE" generate "$TMP/a/x.off" "$TMP/b/x.off" -o "$TMP/file"
expect_error "-o a file/" "folder" -- "$AUTOCAGE" generate "$TMP/a/x.off" -o "$TMP/file/"
expect_error "--jobs 0" "jobs" -- "$AUTOCAGE" generate "$TMP/a/x.off" -o "$TMP/u/" --jobs 0
expect_error "--timeout -1" "timeout" -- "$AUTOCAGE" generate "$TMP/a/x.off" -o "$TMP/u/" --timeout -1
expect_error "--list missing" "nolist.txt" -- "$AUTOCAGE" generate --list "$TMP/nolist.txt" -o "$TMP/u/"
: >"$TMP/empty.txt"
expect_error "empty list" "no models" -- "$AUTOCAGE" generate --list "$TMP/empty.txt" -o "$TMP/u/"
expect_error "--jobs with one cage file" "jobs" -- "$AUTOCAGE" generate "$TMP/a/x.off" -o "$TMP/x.obj" --jobs 2
expect_error "a bad option, once" "step" -- "$AUTOCAGE" generate "$TMP/a/x.off" "$TMP/b/x.off" -o "$TMP/u/" --step -1
[ "$(wc -l <"$TMP/err")" -eq 1 ] || fail "a bad option in a batch: more than one line"

finish
