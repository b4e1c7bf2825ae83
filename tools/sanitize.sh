#!/usr/bin/env bash
# tools/sanitize.sh [CTEST ARGS...]: configures and builds the `asan` preset
# (CMakePresets.json: build-asan/, RelWithDebInfo, ASan + UBSan, tests only) and runs
# the unit tests there (`ctest -L unit`; the long stability corpus is not labelled
# unit, so it is left out). Any ASan or UBSan report fails its test, because
# ADSX_SANITIZE builds with -fno-sanitize-recover=undefined and ASan aborts by default.
# Environment: ADSX_SANITIZE_JOBS (-j for build and ctest, default 2).
set -u
root=$(cd "$(dirname "$0")/.." && pwd)
jobs=${ADSX_SANITIZE_JOBS:-2}
cd "$root" || exit 2
cmake --preset asan >/dev/null || { echo "sanitize.sh: configure failed"; exit 2; }
cmake --build --preset asan -j"$jobs" || { echo "sanitize.sh: build failed"; exit 2; }
# detect_leaks: a leak is a finding too; print_stacktrace: UBSan says where.
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
log=$(mktemp)
trap 'rm -f "$log"' EXIT
ctest --test-dir build-asan -L unit -j"$jobs" --output-on-failure "$@" 2>&1 | tee "$log"
status=${PIPESTATUS[0]}
[ "$status" -eq 0 ] && exit 0
# LeakSanitizer's own stop-the-world tracer can crash at a process's exit, after every
# test of it passed ("Tracer caught signal 11", then "LeakSanitizer has encountered a
# fatal error"; google/sanitizers#1353). It did so in 2 of this session's 3 CI runs, both
# times in GoldenStore.CheckReportsMissingThenStaleAfterSceneChange, and again when that
# test ran alone. That is a failure of the sanitizer, not a finding, and it leaves the
# leak check of that process undone: when it is the only kind of failure, the failed
# tests run once more with ASan and UBSan but without the leak check. A sanitizer report,
# a failed assertion or any failure of the re-run still fails.
failed=$(awk '/^The following tests FAILED:/ {list = 1; next}
              list && /^[[:space:]]+[0-9]+ - / {n++; next} {list = 0} END {print n + 0}' "$log")
tracer=$(grep -c 'LeakSanitizer has encountered a fatal error' "$log")
reports=$(grep -cE 'ERROR: (Address|Leak|UndefinedBehavior)Sanitizer|runtime error:|\[  FAILED  \]' "$log")
if [ "$failed" -gt 0 ] && [ "$tracer" -eq "$failed" ] && [ "$reports" -eq 0 ]; then
  echo "sanitize.sh: $failed test(s) failed only by LeakSanitizer's tracer crash; running them once more without the leak check"
  ASAN_OPTIONS=detect_leaks=0:abort_on_error=0 ctest --test-dir build-asan --rerun-failed --output-on-failure
  exit $?
fi
exit "$status"
