# Sourced by the step-by-step CLI tests (own_renderer.sh, diagnose.sh): a failure prints
# what the last command said and ends the test.
fail() { echo "FAILED: $1"; echo "$out"; exit 1; }
# expect CODE PATTERN... -- COMMAND: COMMAND exits CODE and prints every PATTERN.
expect() {
  local code=$1; shift; local patterns=()
  while [ "$1" != -- ]; do patterns+=("$1"); shift; done; shift
  out=$("$@" 2>&1); local got=$?
  [ "$got" -eq "$code" ] || fail "exit $got, expected $code: $*"
  for p in "${patterns[@]}"; do grep -qF -- "$p" <<<"$out" || fail "no \"$p\" in: $*"; done
}
