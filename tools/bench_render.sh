#!/usr/bin/env bash
# The whole-process cost of a 1024×1024, 1-spp render: `adsx render` against `povray`
# rendering the same scene (the .pov/.ini that `adsx export --to povray` writes, combined
# image only), timed side by side in the same run with hyperfine (median of repeated
# runs). Also the render's own throughput from `adsx render --stats`.
# Usage: tools/bench_render.sh [RUNS]   (default 7). Needs build/adsx, povray, hyperfine.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-7}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

python3 - "$work" <<'PY'
import json, sys
scene = json.load(open("golden/scenes/phong-positional.json"))
scene["name"] = "bench-1024"
scene["image"] = {"width": 1024, "height": 1024}
json.dump(scene, open(sys.argv[1] + "/bench-1024.json", "w"), indent=1)
scene["name"] = "bench-1024-ambient"
scene["effects"] = ["ambient"]
json.dump(scene, open(sys.argv[1] + "/bench-1024-ambient.json", "w"), indent=1)
PY
build/adsx export --to povray "$work/bench-1024.json" -o "$work/pov" > /dev/null
# Only the combined image, the one render `adsx render` is compared with.
sed -i 's/^Declare=ADSX_TERM=.*//' "$work/pov/bench-1024.ini"

echo "== whole process, median of $runs runs (hyperfine) =="
hyperfine --warmup 1 --runs "$runs" --export-json "$work/h.json" \
  -n adsx "build/adsx render $work/bench-1024.json -o $work/ref.exr" \
  -n povray "cd $work/pov && povray bench-1024.ini +O$work/pov.exr" 2>&1 | grep -vE '^\s*$'
python3 - "$work/h.json" <<'PY'
import json, sys
r = {x["command"]: x for x in json.load(open(sys.argv[1]))["results"]}
a, p = r["adsx"]["median"], r["povray"]["median"]
print(f"median adsx {a:.3f} s, povray {p:.3f} s, adsx/povray = {a/p:.3f}")
PY

echo "== render throughput (adsx render --stats), $runs runs =="
for i in $(seq "$runs"); do
  build/adsx render "$work/bench-1024.json" -o "$work/ref.exr" --stats
done | python3 -c '
import re, sys, statistics
rates = [float(m.group(1)) for m in (re.search(r"([0-9.]+) Mrays/s", l) for l in sys.stdin) if m]
print(f"median {statistics.median(rates):.1f} Mrays/s over {len(rates)} runs (min {min(rates):.1f}, max {max(rates):.1f})")'

echo "== ambient only against full ADS (adsx render --stats, render() total), $runs rounds =="
for i in $(seq "$runs"); do
  build/adsx render "$work/bench-1024.json" -o "$work/ref.exr" --stats
  build/adsx render "$work/bench-1024-ambient.json" -o "$work/amb.exr" --stats
done | python3 -c '
import re, sys, statistics
t = {"full": [], "ambient": []}
for l in sys.stdin:
    m = re.search(r"total ([0-9.]+) s", l)
    if m: t["ambient" if l.startswith("bench-1024-ambient:") else "full"].append(float(m.group(1)))
f, a = statistics.median(t["full"]), statistics.median(t["ambient"])
print(f"median render() full ADS {f*1e3:.1f} ms, ambient only {a*1e3:.1f} ms: {f/a:.2f}x faster")'
