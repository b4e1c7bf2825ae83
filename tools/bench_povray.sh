#!/usr/bin/env bash
# What `adsx run --backend povray` costs against one plain POV-Ray process of the same
# scene: adsx renders every term (combined, ambient, diffuse, specular) as frames of one
# POV-Ray run and builds the canonical image; the peer is `povray scene.ini` rendering
# the combined image once (the .pov/.ini of `adsx export --to povray`). Timed side by
# side in the same run with hyperfine (median of repeated runs), at the scene's own size
# (256², as in the suite) and at 1024².
# Usage: tools/bench_povray.sh [RUNS]   (default 9). Needs build/adsx, povray, hyperfine.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-9}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export HOME="$work" POVINI="$work/empty.ini"  # no user configuration, as adsx runs it
: > "$work/empty.ini"

for size in 256 1024; do
  python3 - "$work" "$size" <<'PY'
import json, sys
scene = json.load(open("golden/scenes/phong-positional.json"))
scene["name"] = f"bench-{sys.argv[2]}"
scene["image"] = {"width": int(sys.argv[2]), "height": int(sys.argv[2])}
json.dump(scene, open(f"{sys.argv[1]}/bench-{sys.argv[2]}.json", "w"), indent=1)
PY
  build/adsx export --to povray "$work/bench-$size.json" -o "$work/pov$size" > /dev/null
  echo "== ${size}x${size}: adsx run --backend povray (4 terms) vs one povray process (combined), median of $runs runs =="
  hyperfine --warmup 1 --runs "$runs" --export-json "$work/h$size.json" \
    -n adsx-run "build/adsx run $work/bench-$size.json --backend povray -o $work/run.exr" \
    -n povray "cd $work/pov$size && povray bench-$size.ini +O$work/pov.exr -D -P" 2>&1 | grep -vE '^\s*$'
  python3 - "$work/h$size.json" <<'PY'
import json, sys
r = {x["command"]: x for x in json.load(open(sys.argv[1]))["results"]}
a, p = r["adsx-run"]["median"], r["povray"]["median"]
print(f"median adsx run {a:.3f} s, povray {p:.3f} s, ratio {a/p:.2f} (target <= 2)")
PY
done
