#!/usr/bin/env bash
# expect.sh CODE PATTERN -- COMMAND...: runs COMMAND (with a 60 s timeout), and passes
# only if it exits with CODE and its stderr+stdout contain the fixed string PATTERN
# ("" matches anything). Prints what it got otherwise.
set -u
code=$1; pattern=$2; shift 3
out=$(timeout 60 "$@" 2>&1); got=$?
if [ "$got" -ne "$code" ]; then
  echo "expected exit $code, got $got from: $*"; echo "$out"; exit 1
fi
if [ -n "$pattern" ] && ! grep -qF -- "$pattern" <<<"$out"; then
  echo "output lacks \"$pattern\" from: $*"; echo "$out"; exit 1
fi
lines=$(printf '%s\n' "$out" | grep -c "adsx: error" || true)
if [ "$lines" -gt 1 ]; then echo "more than one error line:"; echo "$out"; exit 1; fi
exit 0
