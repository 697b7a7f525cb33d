#!/usr/bin/env bash
# Degenerate but legal models get a valid cage (or a clear error), never a crash or a hang.
source "$(dirname "$0")/lib.sh"

model() {  # model NAME CONTENT
  printf "$2" >"$TMP/$1"
}
model flat.off 'OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n'
model triangle.obj 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n'
model apart.obj 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 100 0 0\nv 101 0 0\nv 100 1 0\nv 100 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\nf 5 7 6\nf 5 6 8\nf 5 8 7\nf 6 7 8\n'
model tiny.obj 'v 0 0 0\nv 1e-9 0 0\nv 0 1e-9 0\nv 0 0 1e-9\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n'
model huge.obj 'v 1e9 1e9 1e9\nv 2e9 1e9 1e9\nv 1e9 2e9 1e9\nv 1e9 1e9 2e9\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n'
model dup.obj 'v 0 0 0\nv 0 0 0\nv 1 0 0\nv 1 0 0\nv 0 1 0\nv 0 1 0\nv 0 0 1\nv 0 0 1\nf 1 5 3\nf 2 4 8\nf 1 7 6\nf 4 6 7\n'

for f in flat.off triangle.obj apart.obj tiny.obj huge.obj dup.obj; do
  if expect 0 "generate $f" -- "$AUTOCAGE" generate "$TMP/$f" -o "$TMP/$f.cage.obj"; then
    expect 0 "check $f" -- "$AUTOCAGE" check "$TMP/$f" "$TMP/$f.cage.obj"
  fi
done
finish
