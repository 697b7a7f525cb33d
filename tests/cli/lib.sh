# Helpers for the CLI tests: run a command, check its exit code and stderr.
set -u
AUTOCAGE="$1"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
failures=0
passes=0

# expect CODE DESCRIPTION -- COMMAND...: the command exits with CODE (not by a signal).
expect() {
  local want="$1" what="$2"
  shift 3
  timeout "${AUTOCAGE_COMMAND_TIMEOUT:-300}" "$@" >"$TMP/out" 2>"$TMP/err"
  local got=$?
  if [ "$got" -ne "$want" ]; then
    echo "FAIL: $what: exit $got, expected $want"
    sed 's/^/  stderr: /' "$TMP/err" | tail -5
    failures=$((failures + 1))
    return 1
  fi
  passes=$((passes + 1))
  return 0
}

# expect_error DESCRIPTION PATTERN -- COMMAND...: exit 2 with one "error: ...PATTERN..." line.
expect_error() {
  local what="$1" pattern="$2"
  shift 2
  expect 2 "$what" "$@" || return 1
  if ! grep -q "^error: .*$pattern" "$TMP/err"; then
    echo "FAIL: $what: stderr lacks 'error: ...$pattern': $(head -c 300 "$TMP/err")"
    failures=$((failures + 1))
    return 1
  fi
}

finish() {
  echo "$passes passed, $failures failed"
  [ "$failures" -eq 0 ]
}
