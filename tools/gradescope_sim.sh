#!/usr/bin/env bash
# gradescope_sim.sh BUILD COURSE SUBMISSION [ROOT]: one Gradescope run, rehearsed here.
#
# Lays out a fake /autograder in ROOT (default: a new temporary folder): source/ as the
# zip of COURSE/autograder/make-zip.sh unpacks (setup.sh, run_autograder, golden/),
# submission/ a copy of SUBMISSION, results/; then runs source/run_autograder with
# ADSX_AUTOGRADER_ROOT=ROOT (the variable adsx grade --gradescope reads for /autograder)
# under Gradescope's default limits, 768 MB of memory and half a CPU, and reports its wall
# time, its peak memory and the score in results.json.
#
# adsx is run installed, where Gradescope's setup.sh leaves it (the Debian package's
# /usr): BUILD is installed into a prefix (cmake --install) that is laid over /usr in a
# private mount namespace (root, unshare, overlayfs), so the sandbox sees /usr/bin/adsx
# and /usr/share/adsx exactly where a submission could look for them; nothing outside
# this run sees them. Without root or overlayfs it runs BUILD/adsx and says so.
#
# The limits, the first that works: a cgroup v2 (memory.max 768M, cpu.max "50000 100000"),
# a cgroup v1 (memory.limit_in_bytes and memsw 768M, cpu.cfs_quota_us 50000 of 100000),
# systemd-run --scope (MemoryMax=768M, CPUQuota=50%), else prlimit --as=768M and taskset
# to one CPU (a weaker stand-in: virtual memory is not resident memory, one CPU is not
# half). The line "limits:" says which; ADSX_SIM_LIMITS=cgroup2|cgroup1|systemd|prlimit
# tries that one only.
set -euo pipefail
[ $# -ge 3 ] && [ $# -le 4 ] || { echo "usage: gradescope_sim.sh BUILD COURSE SUBMISSION [ROOT]" >&2; exit 2; }
build=$(cd "$1" && pwd) course=$(cd "$2" && pwd) submission=$(cd "$3" && pwd)
root=${4:-$(mktemp -d /tmp/gradescope-sim.XXXXXX)}
mkdir -p "$root" && root=$(cd "$root" && pwd)
memory_mb=768 cpu_quota=50000 cpu_period=100000
die() { echo "gradescope_sim.sh: $*" >&2; exit 1; }
[ -x "$build/adsx" ] || die "$build/adsx: not there"
[ -f "$course/autograder/run_autograder" ] || die "$course/autograder/run_autograder: not there"

# --- /autograder --------------------------------------------------------------------------
rm -rf "$root/source" "$root/submission" "$root/results" "$root/prefix"
mkdir -p "$root/source" "$root/results"
fake_deb=$(mktemp -d)/adsx_0.0.0_sim.deb
: > "$fake_deb"  # setup.sh is not run here: the install below stands for it
sh "$course/autograder/make-zip.sh" "$fake_deb" "$root/autograder.zip" > /dev/null
(cd "$root/source" && unzip -q "$root/autograder.zip")
rm -rf "$(dirname "$fake_deb")"
cp -R "$submission" "$root/submission"

# --- adsx, installed --------------------------------------------------------------------
adsx_env=()
installed=no
if [ "$(id -u)" -eq 0 ] && command -v unshare > /dev/null && grep -qw overlay /proc/filesystems; then
  cmake --install "$build" --prefix "$root/prefix/usr" > "$root/install.log" 2>&1 || die "cmake --install: $(tail -1 "$root/install.log")"
  installed=yes
else
  adsx_env=(ADSX="$build/adsx")
fi

# --- the limits ---------------------------------------------------------------------------
cg_mem="" cg_cpu="" limits="" wrap=()
v1_mem=/sys/fs/cgroup/memory v1_cpu=/sys/fs/cgroup/cpu
method=${ADSX_SIM_LIMITS:-}  # cgroup2, cgroup1, systemd, prlimit: this one only (for testing each)
if [ "${method:-cgroup2}" = cgroup2 ] && [ -f /sys/fs/cgroup/cgroup.controllers ] &&
   grep -qw memory /sys/fs/cgroup/cgroup.controllers &&
   grep -qw cpu /sys/fs/cgroup/cgroup.controllers; then
  # The controllers must be enabled in the parent: the root's subtree_control.
  cg=/sys/fs/cgroup/adsx-gradescope-sim-$$
  if echo "+memory +cpu" > /sys/fs/cgroup/cgroup.subtree_control 2> /dev/null && mkdir "$cg" 2> /dev/null; then
    echo "${memory_mb}M" > "$cg/memory.max" && echo 0 > "$cg/memory.swap.max" 2> /dev/null || true
    echo "$cpu_quota $cpu_period" > "$cg/cpu.max"
    cg_mem=$cg cg_cpu=$cg limits="cgroup v2 $cg: memory.max ${memory_mb}M, cpu.max $cpu_quota $cpu_period"
  fi
elif [ "${method:-cgroup1}" = cgroup1 ] && [ -w "$v1_mem" ] && [ -w "$v1_cpu" ]; then
  own_mem=$(sed -n 's/^[0-9]*:memory://p' /proc/self/cgroup)
  own_cpu=$(sed -n 's/^[0-9]*:cpu\(,cpuacct\)\{0,1\}://p' /proc/self/cgroup | head -1)
  m=$v1_mem${own_mem%/}/adsx-gradescope-sim-$$ c=$v1_cpu${own_cpu%/}/adsx-gradescope-sim-$$
  if mkdir "$m" 2> /dev/null && mkdir "$c" 2> /dev/null; then
    echo $((memory_mb * 1024 * 1024)) > "$m/memory.limit_in_bytes"
    [ -f "$m/memory.memsw.limit_in_bytes" ] && echo $((memory_mb * 1024 * 1024)) > "$m/memory.memsw.limit_in_bytes"
    echo $cpu_period > "$c/cpu.cfs_period_us" && echo $cpu_quota > "$c/cpu.cfs_quota_us"
    cg_mem=$m cg_cpu=$c limits="cgroup v1 ($m, $c): memory.limit_in_bytes ${memory_mb}M (and memsw), cpu.cfs_quota_us $cpu_quota of $cpu_period"
  else
    rmdir "$m" 2> /dev/null || true
  fi
fi
if [ -z "$limits" ] && [ "${method:-systemd}" = systemd ] && [ "$(cat /proc/1/comm 2> /dev/null)" = systemd ] &&
   command -v systemd-run > /dev/null; then
  wrap=(systemd-run --quiet --scope -p MemoryMax=${memory_mb}M -p MemorySwapMax=0 -p CPUQuota=50% --)
  limits="systemd-run --scope: MemoryMax=${memory_mb}M, CPUQuota=50%"
fi
if [ -z "$limits" ]; then
  wrap=(prlimit --as=$((memory_mb * 1024 * 1024)) -- taskset -c 0)
  limits="prlimit --as=${memory_mb}M and taskset -c 0 (no cgroup: virtual memory for resident, one CPU for half)"
fi
cleanup() {
  [ -n "$cg_mem" ] && rmdir "$cg_mem" 2> /dev/null
  [ -n "$cg_cpu" ] && [ "$cg_cpu" != "$cg_mem" ] && rmdir "$cg_cpu" 2> /dev/null
  return 0
}
trap cleanup EXIT

# --- the run ------------------------------------------------------------------------------
# Inside the cgroup from its first instruction: the shell puts itself in, then becomes the run.
inner='for f in $ADSX_SIM_CGROUPS; do echo $$ > "$f"; done
if [ "$ADSX_SIM_INSTALLED" = yes ]; then
  exec unshare -m --propagation private sh -c "mount -t overlay overlay -o lowerdir=$ADSX_SIM_PREFIX/usr:/usr /usr && exec \"\$@\"" sh "$@"
fi
exec "$@"'
cgroups=""
[ -n "$cg_mem" ] && cgroups="$cg_mem/cgroup.procs"
[ -n "$cg_cpu" ] && [ "$cg_cpu" != "$cg_mem" ] && cgroups="$cgroups $cg_cpu/cgroup.procs"
start=$(date +%s.%N)
set +e
env ADSX_AUTOGRADER_ROOT="$root" ADSX_SIM_CGROUPS="$cgroups" ADSX_SIM_INSTALLED=$installed ADSX_SIM_PREFIX="$root/prefix" \
  "${adsx_env[@]}" "${wrap[@]}" /usr/bin/time -f "%M" -o "$root/maxrss" \
  sh -c "$inner" sh bash "$root/source/run_autograder" > "$root/results/stdout" 2>&1
rc=$?
set -e
end=$(date +%s.%N)

# --- what it took -------------------------------------------------------------------------
peak=""
if [ -n "$cg_mem" ] && [ -f "$cg_mem/memory.max_usage_in_bytes" ]; then
  peak="cgroup peak $(( $(cat "$cg_mem/memory.max_usage_in_bytes") / 1048576 )) MiB (resident + page cache)"
elif [ -n "$cg_mem" ] && [ -f "$cg_mem/memory.peak" ]; then
  peak="cgroup peak $(( $(cat "$cg_mem/memory.peak") / 1048576 )) MiB (resident + page cache)"
fi
oom=""  # processes the kernel killed at the memory limit (Gradescope's "Killed")
if [ -n "$cg_mem" ] && [ -f "$cg_mem/memory.oom_control" ]; then
  oom=", OOM kills $(sed -n 's/^oom_kill //p' "$cg_mem/memory.oom_control")"
elif [ -n "$cg_mem" ] && [ -f "$cg_mem/memory.events" ]; then
  oom=", OOM kills $(sed -n 's/^oom_kill //p' "$cg_mem/memory.events")"
fi
throttled=""  # the CPU quota at work: periods in which the run had used up its half CPU
if [ -n "$cg_cpu" ] && [ -f "$cg_cpu/cpu.stat" ]; then
  throttled=", CPU throttled in $(sed -n 's/^nr_throttled //p' "$cg_cpu/cpu.stat") of $(sed -n 's/^nr_periods //p' "$cg_cpu/cpu.stat") periods"
fi
echo "gradescope_sim.sh: $root"
echo "limits: $limits"
echo "adsx: $([ $installed = yes ] && echo "installed from $build, laid over /usr" || echo "$build/adsx (not installed)")"
echo "run_autograder: exit $rc, wall $(awk "BEGIN { printf \"%.1f\", $end - $start }") s, largest process $(( $(tail -1 "$root/maxrss") / 1024 )) MiB${peak:+, $peak}$oom$throttled"
python3 - "$root/results/results.json" << 'EOF'
import json, sys
try:
    r = json.load(open(sys.argv[1]))
except (OSError, ValueError) as e:
    sys.exit(f"results.json: {e}")
tests = r.get("tests", [])
score = r.get("score", sum(t.get("score", 0) for t in tests))
print(f"results.json: score {score} of {sum(t.get('max_score', 0) for t in tests)} in {len(tests)} tests"
      + (f"; output: {r['output'][:300]!r}" if r.get("output") else ""))
EOF
