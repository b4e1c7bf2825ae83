#!/usr/bin/env bash
# What the webgl backends add to `adsx suite` on the golden suite: alternating rounds of
#   base   every backend the suite names but the webgl ones (the peer),
#   webgl  base + the webgl backend (adsx's programs on the 25 golden scenes),
#   all    every backend the suite names (base + every webgl backend: they share one
#          browser, exporters/webgl/runner.h),
# each a whole `adsx suite` process. Prints per variant the median wall and CPU seconds
# and what it adds to base. Usage: tools/bench_webgl.sh [path/to/adsx] [rounds=5]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
adsx=$(realpath "${1:-$root/build/adsx}")
rounds=${2:-5}
[[ -x "$adsx" ]] || { echo "bench_webgl: adsx binary not found (pass it as \$1)" >&2; exit 2; }
command -v chromium > /dev/null || { echo "bench_webgl: chromium is not installed" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# Every backend the golden suite names, in its own spelling.
all=$(python3 -c '
import json, sys
names = []
for c in json.load(open(sys.argv[1]))["cases"]:
    for b in c.get("backends", {}):
        if b not in names: names.append(b)
print(",".join(names))' "$root/golden/suite.json")
base=$(tr , '\n' <<< "$all" | grep -v webgl | paste -sd,)
declare -A lists=([base]="$base" [webgl]="$base,webgl" [all]="$all")
cd "$root/golden"
for ((r = 1; r <= rounds; ++r)); do
  for v in base webgl all; do
    /usr/bin/time -f "%e %U %S" -o "$work/t" "$adsx" suite --suite suite.json --backends "${lists[$v]}" \
      --out "$work/out-$v" > "$work/log" 2>&1 || { echo "bench_webgl: $v failed: $(tail -2 "$work/log")" >&2; exit 1; }
    read -r wall user sys < "$work/t"
    echo "$wall $(echo "$user + $sys" | bc -l)" >> "$work/$v"
  done
done
median() { sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
echo "adsx suite, golden suite, $rounds alternating rounds, medians; $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores"
for v in base webgl all; do
  w=$(cut -d' ' -f1 "$work/$v" | median); c=$(cut -d' ' -f2 "$work/$v" | median)
  [ "$v" = base ] && { bw=$w; bc_=$c; }
  printf '%-6s wall %6.2f s  CPU %6.2f s  adds wall %+6.2f s  CPU %+6.2f s\n' "$v" "$w" "$c" \
    "$(echo "$w - $bw" | bc -l)" "$(echo "$c - $bc_" | bc -l)"
done
