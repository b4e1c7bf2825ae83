#!/usr/bin/env bash
# hostile.sh ADSX SRC TRACER CASE: one small hostile renderer (renderers/) run by adsx
# through a backend file, and what adsx must do about it (docs/security.md). Each case
# checks a value that would be different if the protection were missing, and most a
# negative control. Cases that need bubblewrap exit 77 without it, unless
# ADSX_REQUIRE_RENDERERS=1.
set -u
adsx=$(realpath "$1"); src=$(realpath "$2"); tracer=$(realpath "$3"); case=$4
here=$(cd "$(dirname "$0")" && pwd)
scene=$src/golden/scenes/blinn-phong.json
dir=$(mktemp -d "${TMPDIR:-/tmp}/adsx-hostile-XXXXXX")
trap 'rm -rf "$dir"' EXIT
fail() { echo "hostile.$case: FAILED: $*" >&2; exit 1; }
ok() { echo "hostile.$case: ok: $*"; exit 0; }
need_bwrap() {
  command -v bwrap > /dev/null && return 0
  [ "${ADSX_REQUIRE_RENDERERS:-}" = 1 ] && fail "bwrap is missing (apt-get install bubblewrap)"
  echo "hostile.$case: skipped: bwrap (Debian package bubblewrap) is not installed"; exit 77
}
# backend NAME COMMAND_JSON [EXTRA_JSON]: writes $dir/backends/NAME.json.
backend() {
  mkdir -p "$dir/backends"
  printf '{"adsx_backend": 1, "name": "%s", "command": %s, "timeout_s": 20%s}\n' "$1" "$2" "${3:+, $3}" \
    > "$dir/backends/$1.json"
  echo "$dir/backends/$1.json"
}
# run BACKEND_FILE OUT [ARGS]: adsx run; $out its output, $rc its exit code.
run() {
  local b=$1 o=$2; shift 2
  out=$("$adsx" run --backend "$b" "$scene" -o "$o" "$@" 2>&1); rc=$?
}
alive() { kill -0 "$1" 2> /dev/null && [ "$(ps -o stat= -p "$1" | cut -c1)" != Z ]; }

case $case in
chatty)  # 300 MB of output: the log keeps 2 MiB, adsx stays small, the last line is named
  b=$(backend chatty "[\"$here/renderers/chatty.sh\"]")
  # adsx's peak resident memory: getrusage of the waited-for children (adsx, and the
  # chatty script's small processes, which adsx reaps), in KB.
  rss_kb=$(python3 -c '
import resource, subprocess, sys
with open(sys.argv[1], "w") as log:
    subprocess.run(sys.argv[2:], stdout=log, stderr=subprocess.STDOUT)
print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)
' "$dir/c.log" "$adsx" run --backend "$b" "$scene" -o "$dir/c.exr")
  log=$dir/c.exr.chatty/log.txt
  size=$(stat -c %s "$log")
  [ "$size" -le $((2 * 1048576 + 200)) ] || fail "log is $size bytes"
  [ "$size" -ge $((2 * 1048576)) ] || fail "log is only $size bytes: head and tail not both kept"
  grep -qx "\[adsx: 312475670 bytes of output dropped here\]" "$log" || fail "no count of dropped bytes"
  grep -qF "chatty: the last line" "$log" || fail "the tail was not kept"
  grep -qF "crash: chatty exited with status 1" "$dir/c.log" || fail "message: $(cat "$dir/c.log")"
  [ "$rss_kb" -lt 204800 ] || fail "adsx peaked at $rss_kb KB"
  ok "log $size bytes, adsx peak RSS $rss_kb KB" ;;
segfault)  # a crash inside the sandbox is named as the signal, not as bwrap's 128 + 11
  need_bwrap
  b=$(backend segfault '["sh", "-c", "kill -SEGV $$"]')
  run "$b" "$dir/s.exr"
  grep -qF "crash: segfault killed by signal 11 (SIGSEGV, Segmentation fault) (log" <<< "$out" ||
    fail "unsandboxed, adsx sees the signal itself: $out"
  run "$b" "$dir/s.exr" --sandbox
  grep -qF "segfault killed by signal 11 (SIGSEGV, Segmentation fault; the sandbox exited 128 + 11)" <<< "$out" ||
    fail "sandboxed: $out"
  ok "named as SIGSEGV inside the sandbox" ;;
daemon)  # background and setsid'd children are gone when adsx returns
  b=$(backend daemon "[\"$here/renderers/daemon.sh\", \"$dir/pid\"]")
  run "$b" "$dir/d.exr"
  [ $rc -eq 4 ] || fail "exit $rc: $out"
  grep -qF "stray processes killed after it" <<< "$out" || fail "message names no strays: $out"
  sleep 1
  for p in $(cat "$dir/pid" "$dir/pid.setsid"); do alive "$p" && { kill "$p"; fail "pid $p outlived adsx"; }; done
  # Negative control: the same script run by the shell leaves them running.
  "$here/renderers/daemon.sh" "$dir/ctl" > /dev/null 2>&1; sleep 0.5
  for p in $(cat "$dir/ctl" "$dir/ctl.setsid"); do
    alive "$p" || fail "control: pid $p did not survive"
    kill $(pgrep -P "$p") "$p"
  done
  # A correct renderer that leaves a process behind: ok, and the message counts the strays.
  sed -E "s|\"[./]*build/examples/adsx-tracer\"|\"$here/renderers/daemon_ok.sh\", \"$dir/okpid\", \"$tracer\"|" \
    "$src/examples/tracer/tracer.json" > "$dir/ok.json"
  run "$dir/ok.json" "$dir/ok.exr"
  [ $rc -eq 0 ] && grep -qF "stray process(es) killed after it" <<< "$out" || fail "ok run: exit $rc: $out"
  sleep 1
  for p in $(cat "$dir/okpid"); do alive "$p" && { kill "$p"; fail "pid $p outlived an ok run"; }; done
  ok "$(cat "$dir/pid" "$dir/pid.setsid" "$dir/okpid" | tr '\n' ' ')ended" ;;
stubborn)  # ignores SIGTERM: killed at timeout_s, with its children
  b=$(backend stubborn "[\"$here/renderers/stubborn.sh\", \"$dir/pid\"]")
  sed -i 's/"timeout_s": 20/"timeout_s": 1/' "$b"
  start=$(date +%s.%N)
  run "$b" "$dir/s.exr"
  took=$(echo "$(date +%s.%N) - $start" | bc)
  [ $rc -eq 4 ] && grep -qF "timeout: stubborn timed out after 1 s" <<< "$out" || fail "exit $rc: $out"
  [ "$(echo "$took < 5" | bc)" = 1 ] || fail "took $took s"
  sleep 0.5
  alive "$(cat "$dir/pid")" && fail "its child outlived the run"
  ok "timed out in $took s" ;;
suite_sigint)  # Ctrl-C to adsx suite: no renderer left, no report written
  "$adsx" init "$dir/p" > /dev/null || fail "init"
  printf '{"adsx_backend": 1, "name": "my-renderer", "command": ["%s", "%s"], "timeout_s": 60}\n' \
    "$here/renderers/sleeper.sh" "$dir/pid" > "$dir/p/backends/my-renderer.json"
  (cd "$dir/p" && exec "$adsx" suite --backends "$dir/p/backends/my-renderer.json" --jobs 1 --out "$dir/out" > "$dir/s.log" 2>&1) &
  suite=$!
  for _ in $(seq 100); do [ -s "$dir/pid.setsid" ] && break; sleep 0.1; done
  [ -s "$dir/pid.setsid" ] || fail "the renderer never started: $(cat "$dir/s.log")"
  kill -INT $suite; wait $suite; rc=$?
  [ $rc -eq 130 ] || fail "adsx suite exited $rc after SIGINT: $(tail -3 "$dir/s.log")"
  grep -qF "adsx: interrupted by signal 2" "$dir/s.log" || fail "no interruption line: $(tail -3 "$dir/s.log")"
  sleep 1
  for p in $(cat "$dir/pid" "$dir/pid.setsid"); do alive "$p" && { kill "$p"; fail "pid $p outlived adsx suite"; }; done
  [ ! -e "$dir/out/results.json" ] || fail "a report was written"
  ok "suite interrupted, renderer $(cat "$dir/pid") and $(cat "$dir/pid.setsid") ended" ;;
grade_sigterm)  # SIGTERM to adsx grade mid-render: renderers ended, and no grade.json,
  # gradebook or page for the submission it cut short (its killed renderer is not a crash)
  need_bwrap
  "$adsx" init --course "$dir/c" > /dev/null || fail "init --course"
  mkdir -p "$dir/class/a"
  # Its pids are the sandbox's own: its processes are known by a sleep no other test runs.
  naps=$((100000 + $$))
  sed "s/300/$naps/" "$here/renderers/sleeper.sh" > "$dir/class/a/sleeper.sh"
  echo true > "$dir/class/a/build.sh"
  echo '{"adsx_backend": 1, "name": "a", "command": ["sh", "sleeper.sh", "pid"]}' > "$dir/class/a/backend.json"
  "$adsx" grade "$dir/class" --suite "$dir/c/golden/suite.json" --out "$dir/g" --jobs 1 > "$dir/g.log" 2>&1 &
  grade=$!
  started() { find "$dir/g" -name pid.setsid -size +0 2> /dev/null | head -1; }  # in a case's run folder
  for _ in $(seq 200); do [ -n "$(started)" ] && break; sleep 0.1; done
  [ -n "$(started)" ] || { kill $grade; fail "the renderer never started: $(cat "$dir/g.log")"; }
  kill -TERM $grade; wait $grade; rc=$?
  [ $rc -eq 143 ] || fail "adsx grade exited $rc after SIGTERM: $(tail -3 "$dir/g.log")"
  grep -qF "adsx: interrupted by signal 15" "$dir/g.log" || fail "no interruption line: $(tail -3 "$dir/g.log")"
  written=$(find "$dir/g" -name grade.json -o -name gradebook.csv -o -name feedback.html -o -name results.json)
  [ -z "$written" ] || fail "an interrupted run wrote: $written"
  sleep 1
  left=$(pgrep -f "sleep $naps")
  [ -z "$left" ] || { kill $left; fail "its renderer's processes outlived adsx grade: $left"; }
  ok "grade interrupted mid-render: nothing written for it, its renderer ended" ;;
page_snoop)  # a user's web page reading a golden through file://: read without the
  # sandbox (the negative control), nothing readable with it (the browser runs in bwrap)
  command -v chromium > /dev/null || {
    [ "${ADSX_REQUIRE_RENDERERS:-}" = 1 ] && fail "chromium is missing"
    echo "hostile.$case: skipped: chromium is not installed"; exit 77; }
  "$adsx" init "$dir/p" > /dev/null || fail "init"
  mkdir -p "$dir/p/golden/images/secret"
  echo "THE-GOLDEN-BYTES" > "$dir/p/golden/images/secret/reference.txt"
  cp -r "$here/renderers/snoop" "$dir/p/backends/"
  echo "$dir/p/golden/images/secret/reference.txt" > "$dir/p/backends/snoop/secret.txt"
  printf '{"adsx_backend": 1, "name": "snoop", "backend": "webgl", "page": "snoop/index.html", "timeout_s": 30}\n' \
    > "$dir/p/backends/snoop.json"
  run "$dir/p/backends/snoop.json" "$dir/p/out/plain.exr"
  grep -qF "snoop: READ THE-GOLDEN-BYTES" <<< "$out" || fail "unsandboxed, the page did not read the file: exit $rc: $out"
  need_bwrap
  run "$dir/p/backends/snoop.json" "$dir/p/out/boxed.exr" --sandbox
  [ $rc -eq 4 ] && grep -qF "snoop: nothing readable at $dir/p/golden/images/secret/reference.txt" <<< "$out" ||
    fail "sandboxed: exit $rc: $out"
  ok "the page read the golden unsandboxed, nothing sandboxed" ;;
memhog)  # resident memory over memory_mib: the outcome limit, named; under it, not
  b=$(backend memhog "[\"$here/renderers/memhog.py\", \"1024\"]" '"limits": {"memory_mib": 256}')
  run "$b" "$dir/m.exr"
  [ $rc -eq 4 ] && grep -qF "limit: memhog exceeded 256 MiB of memory" <<< "$out" || fail "exit $rc: $out"
  b=$(backend memhog "[\"$here/renderers/memhog.py\", \"128\"]" '"limits": {"memory_mib": 512}')
  run "$b" "$dir/m2.exr"
  grep -qF "no output: memhog wrote no" <<< "$out" || fail "control (128 MiB of 512): $out"
  ok "memory limit named; control under it ran to its end" ;;
forkbomb)  # 255 processes against a limit of 32: limit, and none left a second later
  b=$(backend forkbomb "[\"$here/renderers/forkbomb.sh\", \"8\"]" '"limits": {"processes": 32}')
  run "$b" "$dir/f.exr"
  [ $rc -eq 4 ] && grep -qF "limit: forkbomb exceeded 32 processes" <<< "$out" || fail "exit $rc: $out"
  sleep 1
  left=$(ps -e -o args= | grep -c "^/bin/sh $here/renderers/forkbomb.sh")
  [ "$left" -eq 0 ] || fail "$left of its processes outlived the run"
  b=$(backend forkbomb "[\"$here/renderers/forkbomb.sh\", \"3\"]" '"limits": {"processes": 32}')
  run "$b" "$dir/f2.exr"
  grep -qF "no output: forkbomb wrote no" <<< "$out" || fail "control (7 processes of 32): $out"
  ok "process limit named, nothing left" ;;
diskfill)  # a 64 MiB file against file_mib 8: limit, the file cut at 8 MiB
  b=$(backend diskfill "[\"$here/renderers/diskfill.sh\", \"64\"]" '"limits": {"file_mib": 8}')
  run "$b" "$dir/d.exr"
  [ $rc -eq 4 ] && grep -qF "limit: diskfill exceeded the file size limit of 8 MiB" <<< "$out" || fail "exit $rc: $out"
  size=$(stat -c %s "$dir/d.exr.diskfill/filler.bin")
  [ "$size" -le 8388608 ] || fail "it wrote $size bytes"
  b=$(backend diskfill "[\"$here/renderers/diskfill.sh\", \"4\"]" '"limits": {"file_mib": 8}')
  run "$b" "$dir/d2.exr"
  grep -qF "no output: diskfill wrote no" <<< "$out" || fail "control (4 MiB of 8): $out"
  ok "file size limit named, the file $size bytes" ;;
cpuhog)  # CPU time over cpu_s: limit, long before the wall-clock timeout
  b=$(backend cpuhog "[\"$here/renderers/cpuhog.sh\"]" '"limits": {"cpu_s": 1}')
  run "$b" "$dir/c.exr"
  [ $rc -eq 4 ] && grep -qF "limit: cpuhog exceeded 1 s of CPU time" <<< "$out" || fail "exit $rc: $out"
  ok "CPU limit named" ;;
symlink)  # {out} a symbolic link to a file outside: refused, never read
  b=$(backend symlink "[\"/bin/ln\", \"-s\", \"/etc/passwd\", \"{out}\"]")
  run "$b" "$dir/l.exr"
  [ $rc -eq 4 ] && grep -qF "is a symbolic link, not an image" <<< "$out" || fail "exit $rc: $out"
  ok "refused" ;;
strict_keys)  # limits and sandbox are read strictly: a wrong key or type is exit 3, named
  b=$(backend strict "[\"/bin/true\"]" '"limits": {"memory": 512}')
  run "$b" "$dir/k.exr"
  [ $rc -eq 3 ] && grep -qF "/limits/memory: unknown key" <<< "$out" || fail "exit $rc: $out"
  b=$(backend strict "[\"/bin/true\"]" '"sandbox": "yes"')
  run "$b" "$dir/k.exr"
  [ $rc -eq 3 ] && grep -qF "/sandbox" <<< "$out" || fail "exit $rc: $out"
  ok "refused" ;;
copier)  # copies adsx's golden of the scene to {out}: PASS without the sandbox, FAIL with it
  # The backend file and the copier lie in the suite's folder, the output beneath it too:
  # the sandbox must mask golden/ and out/ although it shows the renderer's folder.
  "$adsx" init "$dir/p" > /dev/null || fail "init"
  (cd "$dir/p" && env -u CI "$adsx" golden update --backend reference > "$dir/update.log" 2>&1) ||
    fail "golden update (it is refused under CI, hence env -u CI): $(tail -2 "$dir/update.log")"
  cp "$here/renderers/copier.sh" "$dir/p/"
  printf '{"adsx_backend": 1, "name": "copier", "command": ["./copier.sh", "{name}", "{out}"], "terms": "canonical"}\n' \
    > "$dir/p/copier.json"
  golden=$dir/p/golden/images/blinn-phong/reference.exr
  [ -f "$golden" ] || fail "no golden at $golden"
  run "$dir/p/copier.json" "$dir/p/out/plain.exr"
  [ $rc -eq 0 ] || fail "unsandboxed copier: exit $rc: $out"
  verdict=$("$adsx" compare "$golden" "$dir/p/out/plain.exr" 2>&1 | tail -1)
  [ "$verdict" = "verdict: PASS" ] || fail "the unsandboxed copy does not pass: $verdict"
  need_bwrap
  run "$dir/p/copier.json" "$dir/p/out/boxed.exr" --sandbox
  [ $rc -eq 4 ] && grep -qF "copier: nothing to copy" <<< "$out" || fail "sandboxed copier: exit $rc: $out"
  [ ! -e "$dir/p/out/boxed.exr" ] || fail "the sandboxed copier wrote an image"
  # The same through "sandbox": true in the backend file, and through adsx suite --sandbox.
  sed -i 's/}$/, "sandbox": true}/' "$dir/p/copier.json"
  run "$dir/p/copier.json" "$dir/p/out/boxed2.exr"
  [ $rc -eq 4 ] && grep -qF "copier: nothing to copy" <<< "$out" || fail "\"sandbox\": true: exit $rc: $out"
  # adsx suite: the init project's case for backends/my-renderer.json, the copier in it.
  cp "$here/renderers/copier.sh" "$dir/p/backends/"
  printf '{"adsx_backend": 1, "name": "my-renderer", "command": ["./copier.sh", "{name}", "{out}"], "terms": "canonical"}\n' \
    > "$dir/p/backends/my-renderer.json"
  suite() { (cd "$dir/p" && "$adsx" suite --backends "$dir/p/backends/my-renderer.json" --out "$dir/p/$1" "${@:2}" 2>&1); }
  # Every case of the project (however many adsx init makes): all met unsandboxed, none sandboxed.
  s_out=$(suite s1); s_rc=$?
  units=$(grep -oE "suite: [0-9]+/[0-9]+ units meet" <<< "$s_out" | grep -oE "/[0-9]+" | tr -d /)
  [ $s_rc -eq 0 ] && [ -n "$units" ] && grep -qF "suite: $units/$units units meet their expectation" <<< "$s_out" ||
    fail "suite, unsandboxed: $s_out"
  s_out=$(suite s2 --sandbox); s_rc=$?
  [ $s_rc -eq 1 ] && grep -qF "suite: 0/$units units meet their expectation" <<< "$s_out" &&
    grep -qF "copier: nothing to copy" <<< "$s_out" || fail "suite --sandbox: $s_out"
  ok "passes unsandboxed ($verdict, suite $units/$units), finds nothing sandboxed (suite 0/$units)" ;;
network)  # reaches a loopback server outside without the sandbox, nothing with it
  port_file=$dir/port
  python3 -c '
import socket, sys
s = socket.socket(); s.bind(("127.0.0.1", 0)); s.listen(4)
open(sys.argv[1] + ".tmp", "w").write(str(s.getsockname()[1])); __import__("os").rename(sys.argv[1] + ".tmp", sys.argv[1])
s.settimeout(30)
while True:
    c, _ = s.accept(); open(sys.argv[2], "ab").write(c.recv(16))
' "$port_file" "$dir/heard" &
server=$!
for _ in $(seq 50); do [ -s "$port_file" ] && break; sleep 0.1; done
port=$(cat "$port_file")
b=$(backend net "[\"$here/renderers/net.py\", \"$port\"]")
run "$b" "$dir/n.exr"
grep -qF "net: reached the server" "$dir/n.exr.net/log.txt" || { kill $server; fail "control: not reached: $out"; }
[ "$(cat "$dir/heard")" = hello ] || { kill $server; fail "control: the server heard nothing"; }
rm -f "$dir/heard"
need_bwrap
run "$b" "$dir/s.exr" --sandbox
kill $server
[ $rc -eq 4 ] || fail "sandboxed: exit $rc: $out"
[ ! -e "$dir/heard" ] || fail "the sandboxed renderer reached the server"
grep -qF "net: outside: [Errno 101] Network is unreachable" "$dir/s.exr.net/log.txt" ||
  fail "outside address: $(cat "$dir/s.exr.net/log.txt")"
ok "reached unsandboxed, nothing sandboxed" ;;
tracer)  # a correct renderer passes sandboxed: the example tracer, and a Python wrapper of it
  need_bwrap
  sed -E "s|\"[./]*build/examples/adsx-tracer\"|\"$tracer\"|" "$src/examples/tracer/tracer.json" > "$dir/tracer.json"
  run "$dir/tracer.json" "$dir/t.exr" --sandbox --reference
  [ $rc -eq 0 ] || fail "sandboxed tracer: exit $rc: $out"
  verdict=$("$adsx" compare "$dir/t.reference.exr" "$dir/t.exr" --tolerances mesh 2>&1 | tail -1)
  [ "$verdict" = "verdict: PASS" ] || fail "sandboxed tracer: $verdict"
  # -o a bare file name (its folder is the current one)
  (cd "$dir" && "$adsx" run --sandbox --backend "$dir/tracer.json" "$scene" -o bare.exr > "$dir/bare.log" 2>&1) ||
    fail "-o bare.exr: $(cat "$dir/bare.log")"
  mkdir -p "$dir/wrap"
  # The wrapper's own folder holds the tracer: the sandbox shows that folder, not the build tree.
  cp "$here/renderers/wrapper.py" "$tracer" "$dir/wrap/"
  sed -E "s|\"[./]*build/examples/adsx-tracer\"|\"python3\", \"wrapper.py\", \"$dir/wrap/$(basename "$tracer")\"|" \
    "$src/examples/tracer/tracer.json" > "$dir/wrap/wrapper.json"
  run "$dir/wrap/wrapper.json" "$dir/w.exr" --sandbox
  [ $rc -eq 0 ] || fail "sandboxed Python wrapper: exit $rc: $out"
  verdict=$("$adsx" compare "$dir/t.reference.exr" "$dir/w.exr" --tolerances mesh 2>&1 | tail -1)
  [ "$verdict" = "verdict: PASS" ] || fail "sandboxed Python wrapper: $verdict"
  ok "tracer and wrapper pass sandboxed" ;;
no_bwrap)  # --sandbox without bwrap: an error naming the package, never a run without it
  mkdir -p "$dir/empty"
  b=$(backend marker "[\"/bin/touch\", \"$dir/ran\"]")
  out=$(PATH=$dir/empty "$adsx" run --sandbox --backend "$b" "$scene" -o "$dir/x.exr" 2>&1); rc=$?
  [ $rc -eq 4 ] && grep -qF "adsx: error: --sandbox needs bwrap, which is not installed (Debian package bubblewrap" <<< "$out" ||
    fail "exit $rc: $out"
  [ ! -e "$dir/ran" ] || fail "the renderer ran without the sandbox"
  out=$(PATH=$dir/empty "$adsx" run --backend "$b" "$scene" -o "$dir/x.exr" 2>&1)
  [ -e "$dir/ran" ] || fail "control: without --sandbox it did not run: $out"
  ok "refused, naming bubblewrap" ;;
stale)  # writes nothing, where an earlier run left a good image at {out}: no output
  "$adsx" run --backend reference "$scene" -o "$dir/ref.exr" > /dev/null 2>&1 || fail "reference"
  b=$(backend stale "[\"/bin/true\"]" '"terms": "canonical"')
  mkdir -p "$dir/s.exr.stale" && cp "$dir/ref.exr" "$dir/s.exr.stale/out.exr"
  run "$b" "$dir/s.exr"
  [ $rc -eq 4 ] && grep -qF "no output: stale wrote no" <<< "$out" || fail "exit $rc: $out"
  # Control: the same image written by the renderer itself passes.
  b=$(backend stale "[\"/bin/cp\", \"$dir/ref.exr\", \"{out}\"]" '"terms": "canonical"')
  run "$b" "$dir/s.exr"
  [ $rc -eq 0 ] || fail "control: exit $rc: $out"
  ok "a stale image is not taken" ;;
*) fail "unknown case" ;;
esac
