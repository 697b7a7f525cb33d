#!/usr/bin/env bash
# PLY and glTF through the CLI: the bunny written as ASCII PLY, binary PLY (both byte orders),
# glTF and GLB gives the cage the OBJ gives, cages are written in every format and read back, and
# malformed PLY and glTF files are one-line errors (exit 2) that leave no output behind.
# Usage: formats_test.sh AUTOCAGE ASSETS MESH_CONVERT
source "$(dirname "$0")/lib.sh"
ASSETS="$2"
CONVERT="$3"
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

B="$TMP/bunny"
expect 0 "cage of the OBJ" -- "$AUTOCAGE" generate "$ASSETS/bunny.obj" -o "$TMP/cage_obj.obj" --faces 300
for e in ascii le be; do
  expect 0 "bunny to $e PLY" -- "$CONVERT" "$ASSETS/bunny.obj" "${B}_$e.ply" --ply "$e"
  expect 0 "cage of the $e PLY" -- "$AUTOCAGE" generate "${B}_$e.ply" -o "$TMP/cage_$e.obj" --faces 300
  cmp -s "$TMP/cage_obj.obj" "$TMP/cage_$e.obj" || fail "the $e PLY bunny's cage differs from the OBJ's"
done
head -c 200 "${B}_be.ply" | grep -q "format binary_big_endian 1.0" || fail "no big-endian header"

# glTF holds floats: its cage is the cage of the bunny with every coordinate rounded to float.
expect 0 "bunny rounded to float" -- "$CONVERT" "$ASSETS/bunny.obj" "${B}_float.obj" --float
expect 0 "cage of the float OBJ" -- "$AUTOCAGE" generate "${B}_float.obj" -o "$TMP/cage_float.obj" --faces 300
for ext in gltf glb; do
  expect 0 "bunny to .$ext" -- "$CONVERT" "$ASSETS/bunny.obj" "$B.$ext"
  expect 0 "cage of the .$ext" -- "$AUTOCAGE" generate "$B.$ext" -o "$TMP/cage_$ext.obj" --faces 300
  cmp -s "$TMP/cage_float.obj" "$TMP/cage_$ext.obj" || fail "the .$ext bunny's cage differs from the float OBJ's"
done

# Cages written in each format read back as the same mesh (PLY exactly, glTF as floats), and
# check, render and deform take them.
for ext in ply gltf glb; do
  expect 0 "cage as .$ext" -- "$AUTOCAGE" generate "$ASSETS/bunny.obj" -o "$TMP/cage.$ext" --faces 300
  expect 0 "check the .$ext cage" -- "$AUTOCAGE" check "${B}_le.ply" "$TMP/cage.$ext"
  expect 0 ".$ext cage back to OBJ" -- "$CONVERT" "$TMP/cage.$ext" "$TMP/back_$ext.obj"
done
cmp -s "$TMP/cage_obj.obj" "$TMP/back_ply.obj" || fail "the PLY cage does not read back exactly"
expect 0 "OBJ cage rounded to float" -- "$CONVERT" "$TMP/cage_obj.obj" "$TMP/cage_obj_float.obj" --float
for ext in gltf glb; do
  cmp -s "$TMP/cage_obj_float.obj" "$TMP/back_$ext.obj" || fail "the .$ext cage does not read back as floats"
done
expect 0 "render a GLB model with a PLY cage" -- "$AUTOCAGE" render "$B.glb" --cage "$TMP/cage.ply" -o "$TMP/r.png" --size 160x120
expect 0 "deform a PLY model to GLB" -- "$AUTOCAGE" deform "${B}_le.ply" "$TMP/cage.ply" "$TMP/cage.ply" -o "$TMP/same.glb"
expect 0 "the deformed GLB reads" -- "$CONVERT" "$TMP/same.glb" "$TMP/same.obj"

# Malformed files: exit 2, one line naming the file, no output written, an existing one kept.
bad() { printf "$2" >"$TMP/$1"; }
bad truncated.ply 'ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n\0\0\0\0\0\0\0\0'
bad counts.ply 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n'
bad lying.ply 'ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n'
bad index.ply 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n'
bad nan.ply 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n'
bad format.ply 'ply\nformat binary_middle_endian 1.0\nend_header\n'
bad twice.ply 'ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n8 0 1 2 3 0 1 2 3\n'
bad json.gltf '{"asset": {"version": "2.0"},,}'
bad magic.glb 'glTf\2\0\0\0\24\0\0\0\0\0\0\0JSON'
bad truncated.glb 'glTF\2\0\0\0\200\0\0\0'
sed 's/data:application[^"]*/missing.bin/' "$B.gltf" >"$TMP/nobuffer.gltf"
python3 - "$B.gltf" "$TMP" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
d["accessors"][1]["count"] = 99999; json.dump(d, open(sys.argv[2] + "/range.gltf", "w"))
d = json.load(open(sys.argv[1]))
d["nodes"][0]["children"] = [0]; json.dump(d, open(sys.argv[2] + "/cycle.gltf", "w"))
PY
OUT="$TMP/existing.obj"
printf 'keep me\n' >"$OUT"
for f in truncated.ply counts.ply lying.ply index.ply nan.ply format.ply twice.ply json.gltf \
         magic.glb truncated.glb nobuffer.gltf range.gltf cycle.gltf; do
  expect_error "malformed $f" "$f: " -- "$AUTOCAGE" generate "$TMP/$f" -o "$OUT"
  [ "$(wc -l <"$TMP/err")" -eq 1 ] || fail "$f: more than one line on stderr: $(cat "$TMP/err")"
  expect_error "malformed $f as a cage" "$f: " -- "$AUTOCAGE" check "$ASSETS/bunny.obj" "$TMP/$f"
  expect_error "malformed $f to deform" "$f: " -- "$AUTOCAGE" deform "$TMP/$f" "$TMP/cage.ply" "$TMP/cage.ply" -o "$TMP/never.ply"
done
[ "$(cat "$OUT")" = "keep me" ] || fail "an existing output was changed"
[ ! -e "$TMP/never.ply" ] || fail "deform wrote an output from a bad input"
ls -a "$TMP" | grep -q '\.tmp\.' && fail "a temporary file was left behind"
finish
