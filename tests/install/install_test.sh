#!/usr/bin/env bash
# `cmake --install` makes a prefix that runs on its own: installed into a staging prefix, copied
# to another path, and run there with the source and build trees hidden (a mount namespace lays
# an empty folder over each, when the system allows one; else the copy alone): autocage generate
# and check on the installed bunny, the viewer on its default model under Xvfb (it must find the
# installed bunny and draw with its built-in shaders), the Python module from where it was
# installed, and the add-on's zip.
# usage: install_test.sh BUILD_DIR SOURCE_DIR PYTHON PYTHON_INSTALL_DIR [WITH_XVFB PNG_CHECK]
set -u
BUILD="$1" SOURCE="$2" PYTHON="$3" PYDIR="$4" WITH_XVFB="${5:-}" PNG_CHECK="${6:-}"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

cmake --install "$BUILD" --prefix "$TMP/stage" >"$TMP/install.log" 2>&1 || { cat "$TMP/install.log"; exit 1; }
cp -a "$TMP/stage" "$TMP/prefix" && rm -rf "$TMP/stage"
P="$TMP/prefix"
# The X server launcher lives in the source tree, which is hidden while the prefix runs.
if [ -n "$WITH_XVFB" ]; then cp "$WITH_XVFB" "$TMP/with_xvfb.sh"; fi
for f in bin/autocage share/autocage/assets/bunny.obj share/autocage/assets/cow.off \
         share/autocage/blender/autocage_blender.zip "$PYDIR/autocage/__init__.py"; do
  [ -s "$P/$f" ] || fail "not installed: $f"
done
ls "$P/$PYDIR"/autocage/_autocage*.so >/dev/null 2>&1 || fail "not installed: the Python extension"
"$PYTHON" -c "import sys, zipfile; assert 'autocage_blender/__init__.py' in zipfile.ZipFile(sys.argv[1]).namelist()" \
  "$P/share/autocage/blender/autocage_blender.zip" || fail "the add-on's zip lacks __init__.py"

# What runs from the prefix, written out so that it can run in the namespace.
cat >"$TMP/run.sh" <<SCRIPT
set -u
cd "$TMP"
failures=0
fail() { echo "FAIL: \$*"; failures=\$((failures + 1)); }
if [ -e "$SOURCE/CMakeLists.txt" ]; then echo "note: the source tree is still visible"; else echo "the source and build trees are hidden"; fi
"$P/bin/autocage" generate "$P/share/autocage/assets/bunny.obj" -o cage.obj --faces 300 2>gen.err ||
  { cat gen.err; fail "installed autocage generate"; }
"$P/bin/autocage" check "$P/share/autocage/assets/bunny.obj" cage.obj >/dev/null || fail "installed autocage check"
PYTHONPATH="$P/$PYDIR" LD_PRELOAD="${AUTOCAGE_PYTHON_PRELOAD:-}" "$PYTHON" -c "
import autocage, sys
assert autocage.__file__.startswith('$P/'), autocage.__file__
V, F = autocage.load('$P/share/autocage/assets/hand.off')
CV, CF, report = autocage.generate(V, F, faces=200)
assert report['check']['valid'] and 0 < len(CF) <= 200
" || fail "the installed Python module"
if [ -x "$P/bin/autocage-viewer" ] && [ -n "$WITH_XVFB" ]; then
  printf 'expect-model $P/share/autocage/assets/bunny.obj\nrun-to cage\nexpect-stage cage\nscreenshot shot.png\nquit\n' >viewer.txt
  sh "$TMP/with_xvfb.sh" 1024x768x24 "$P/bin/autocage-viewer" --script viewer.txt >viewer.log 2>&1 ||
    { tail -20 viewer.log; fail "the installed viewer on its default model"; }
  [ -s shot.png ] && echo "the viewer opened the installed bunny and drew its cage" ||
    fail "the installed viewer wrote no screenshot"
fi
exit \$failures
SCRIPT
if unshare -m true 2>/dev/null; then
  unshare -m bash -c "mount -t tmpfs none '$BUILD' && mount -t tmpfs none '$SOURCE' && exec bash '$TMP/run.sh'" ||
    failures=$((failures + $?))
else
  echo "note: no mount namespace here: running the copied prefix with the trees in place"
  bash "$TMP/run.sh" || failures=$((failures + $?))
fi
if [ -s "$TMP/shot.png" ] && [ -n "$PNG_CHECK" ]; then
  "$PNG_CHECK" "$TMP/shot.png" >/dev/null || fail "the installed viewer's screenshot is blank"
fi
[ -x "$P/bin/autocage-viewer" ] || echo "note: no viewer built, not tested"
echo "$failures failed"
[ "$failures" -eq 0 ]
