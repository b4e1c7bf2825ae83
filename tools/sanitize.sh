#!/usr/bin/env bash
# tools/sanitize.sh [CTEST ARGS...]: configures and builds the `asan` preset
# (CMakePresets.json: build-asan/, clang, RelWithDebInfo, ASan + UBSan, tests only) and runs
# the unit tests there (`ctest -L unit`; the long stability corpus is not labelled
# unit, so it is left out). Any ASan or UBSan report fails its test, because
# ADSX_SANITIZE builds with -fno-sanitize-recover=undefined and ASan aborts by default.
# clang rather than g++: g++ spent ~16 min of CPU-bound wall on this build on 2 cores
# (174 s on render/renderer.cpp alone, its 384 kernel instantiations), clang ~7.5 min.
# Environment: ADSX_SANITIZE_JOBS (-j for build and ctest, default 2).
set -u
root=$(cd "$(dirname "$0")/.." && pwd)
jobs=${ADSX_SANITIZE_JOBS:-2}
cd "$root" || exit 2
cmake --preset asan >/dev/null || { echo "sanitize.sh: configure failed"; exit 2; }
cmake --build --preset asan -j"$jobs" || { echo "sanitize.sh: build failed"; exit 2; }
# detect_leaks: a leak is a finding too; print_stacktrace: UBSan says where.
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# LeakSanitizer once crashed at exit in one test (src/image/CMakeLists.txt says why and
# how the ASan build avoids it); a crash of the sanitizer fails the test like a finding.
exec ctest --test-dir build-asan -L unit -j"$jobs" --output-on-failure "$@"
