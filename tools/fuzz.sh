#!/usr/bin/env bash
# tools/fuzz.sh [SECONDS]: builds the libFuzzer targets (tests/fuzz) in build-fuzz/ with
# clang, ASan and UBSan, and runs each one for SECONDS (default 60) on a copy of its
# seed corpus. Exit 0 when no fuzzer found anything; otherwise non-zero, with each
# crashing input saved as tests/fuzz/findings/<fuzzer>-<kind>-<hash>.
# Environment: ADSX_FUZZERS (name:corpus pairs to run, default all three),
# ADSX_FUZZ_BUILD (build dir, default build-fuzz), ADSX_FUZZ_JOBS (-j for
# the build, default 2), ADSX_FUZZ_SEED (libFuzzer's -seed; unset: a new random seed
# each run). With a seed and an empty scratch corpus a run tries the same inputs in the
# same order on every machine, so CI's result can be reproduced; exploring is done
# without one.
set -u
root=$(cd "$(dirname "$0")/.." && pwd)
build=${ADSX_FUZZ_BUILD:-$root/build-fuzz}
seconds=${1:-60}
jobs=${ADSX_FUZZ_JOBS:-2}
seed_flag=()
[ -n "${ADSX_FUZZ_SEED:-}" ] && seed_flag=(-seed="$ADSX_FUZZ_SEED")
fuzzers=${ADSX_FUZZERS:-"fuzz_scene_loader:corpus_scene fuzz_image_checks:corpus_image fuzz_any_image:corpus_any_image"}

mkdir -p "$build"
cmake -S "$root" -B "$build" -G Ninja \
  -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link \
  -DADSX_FUZZ=ON -DADSX_SANITIZE=ON -DADSX_BUILD_BENCH=OFF >"$build/configure.log" 2>&1 ||
  { cat "$build/configure.log"; echo "fuzz.sh: configure failed"; exit 2; }
cmake --build "$build" --target fuzz_scene_loader fuzz_image_checks fuzz_any_image -j"$jobs" || {
  echo "fuzz.sh: build failed"; exit 2; }

findings=$root/tests/fuzz/findings
mkdir -p "$findings"
status=0
for entry in $fuzzers; do
  name=${entry%%:*}
  seeds=$root/tests/fuzz/${entry#*:}
  # The fuzzer adds what it learns to its first corpus directory: keep the repository's
  # seeds read-only and let it grow a scratch copy.
  work=$build/corpus/$name
  [ -n "${ADSX_FUZZ_SEED:-}" ] && rm -rf "$work"
  mkdir -p "$work"
  echo "== $name: ${seconds}s${ADSX_FUZZ_SEED:+, seed $ADSX_FUZZ_SEED}"
  # fuzz_any_image runs OpenImageIO's readers and their worker threads: LeakSanitizer's
  # tracer crashes on those ("Tracer caught signal 11", the fault src/image/CMakeLists.txt
  # describes), so leaks are not checked there; ASan's and UBSan's reports still are.
  leaks=1
  [ "$name" = fuzz_any_image ] && leaks=0
  # halt_on_error: the first ASan/UBSan report ends the run with the input saved.
  ASAN_OPTIONS=halt_on_error=1:detect_leaks=$leaks UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    "$build/$name" "${seed_flag[@]}" -detect_leaks=$leaks -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="$findings/$name-" -print_final_stats=1 "$work" "$seeds" \
    >"$build/$name.log" 2>&1
  rc=$?
  tail -n 25 "$build/$name.log"
  if [ "$rc" -ne 0 ]; then
    echo "fuzz.sh: $name FOUND SOMETHING (exit $rc); input in $findings/, log $build/$name.log"
    status=1
  fi
done
exit $status
