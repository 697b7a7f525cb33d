#!/bin/sh
# Runs a command on its own Xvfb display and exits with the command's status.
# usage: with_xvfb.sh WIDTHxHEIGHTxDEPTH COMMAND [ARGS...]
#
# Xvfb picks a free display itself and writes its number to -displayfd once it accepts clients,
# so nothing races for a display number or a lock file, and no authority file has to be made and
# removed (Xvfb started without -auth takes local clients only).
set -u
if [ $# -lt 2 ]; then
  echo "usage: with_xvfb.sh WIDTHxHEIGHTxDEPTH COMMAND [ARGS...]" >&2
  exit 2
fi
screen="$1"
shift

dir=$(mktemp -d "${TMPDIR:-/tmp}/with_xvfb.XXXXXX") || exit 1
Xvfb -displayfd 3 -screen 0 "$screen" -nolisten tcp 3>"$dir/display" 2>"$dir/xvfb.log" &
xvfb=$!

# The display number arrives when the server is ready; give up after 30 s or if Xvfb exits.
tries=0
display=
while :; do
  display=$(sed -n 1p "$dir/display" 2>/dev/null)
  [ -n "$display" ] && break
  if ! kill -0 "$xvfb" 2>/dev/null || [ $tries -ge 300 ]; then
    echo "with_xvfb.sh: Xvfb did not start:" >&2
    tail -5 "$dir/xvfb.log" >&2
    kill "$xvfb" 2>/dev/null
    rm -rf "$dir"
    exit 1
  fi
  tries=$((tries + 1))
  sleep 0.1
done

DISPLAY=":$display" XAUTHORITY="$dir/none" "$@"
status=$?
kill "$xvfb" 2>/dev/null
wait "$xvfb" 2>/dev/null
rm -rf "$dir"
exit $status
