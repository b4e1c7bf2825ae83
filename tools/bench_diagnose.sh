#!/usr/bin/env bash
# Times what a user waits for when a unit fails at 256x256: `adsx diagnose` (every
# catalogued mistake rendered and compared, pairs, the ranking) beside the `adsx compare`
# that found the failure (the peer), whole processes, on B images made with
# `adsx render --mistake` (one mistake each, and one pair), and on the 8-bit pictures of
# a planted example tracer (its terms apart, judged in code values).
# Usage: tools/bench_diagnose.sh [path/to/adsx] [runs]   (runs default 7; medians)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
adsx=${1:-$root/build/adsx}
runs=${2:-7}
[[ -x "$adsx" ]] || { echo "bench_diagnose: adsx binary not found (pass it as \$1)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

median_of_runs() {  # command → median wall time in seconds over $runs runs
  local times=()
  for ((i = 0; i < runs; ++i)); do
    local t0 t1
    t0=$(date +%s.%N)
    bash -c "$1" >/dev/null 2>&1 || true  # both exit 1 on a failing B
    t1=$(date +%s.%N)
    times+=("$(echo "$t1 - $t0" | bc -l)")
  done
  printf '%s\n' "${times[@]}" | sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'
}

# scene mistakes...: 256x256, one sample per pixel, as the unit's B.
cases=("backlit specular-not-gated"
       "phong-positional blinn-for-phong"
       "mesh-coarse no-renormalise"
       "spot-attenuation spot-cone-ignored"
       "backlit specular-not-gated gamma-twice")
printf '%-44s %10s %10s %7s  %s\n' "case (256x256)" "diagnose" "compare" "ratio" "diagnosis"
for c in "${cases[@]}"; do
  read -r scene_name mistakes <<<"$c"
  scene=$work/$scene_name.json
  python3 - "$root/golden/scenes/$scene_name.json" "$scene" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s.setdefault("image", {})
s["image"].update({"width": 256, "height": 256, "samples_per_pixel": 1})
json.dump(s, open(sys.argv[2], "w"))
PY
  flags=""
  for m in $mistakes; do flags+=" --mistake $m"; done
  "$adsx" render "$scene" -o "$work/a.exr" >/dev/null
  "$adsx" render "$scene" $flags -o "$work/b.exr" >/dev/null
  line=$("$adsx" diagnose "$work/a.exr" "$work/b.exr" --scene-file "$scene" -t mesh | head -1 || true)
  d=$(median_of_runs "$adsx diagnose $work/a.exr $work/b.exr --scene-file $scene -t mesh")
  p=$(median_of_runs "$adsx compare $work/a.exr $work/b.exr -t mesh -q")
  printf '%-44s %9.3fs %9.3fs %6.1fx  %s\n' "$scene_name +${flags// --mistake / }" "$d" "$p" \
    "$(echo "$d / $p" | bc -l)" "${line:0:90}"
done

# The example tracer with a planted mistake: 8-bit pictures, one per term.
tracer_case() {  # scene bug
  local scene=$work/$1.json
  python3 - "$root/golden/scenes/$1.json" "$scene" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s["image"].update({"width": 256, "height": 256, "samples_per_pixel": 1})
json.dump(s, open(sys.argv[2], "w"))
PY
  "$adsx" run --backend "$root/examples/tracer/bugs/$2.json" "$scene" -o "$work/t.exr" --reference >/dev/null
  local tol=$root/tests/planted/tracer-8bit.json
  local line d p
  line=$("$adsx" diagnose "$work/t.reference.exr" "$work/t.exr" --scene-file "$scene" -t "$tol" | head -1 || true)
  d=$(median_of_runs "$adsx diagnose $work/t.reference.exr $work/t.exr --scene-file $scene -t $tol")
  p=$(median_of_runs "$adsx compare $work/t.reference.exr $work/t.exr -t $tol -q")
  printf '%-44s %9.3fs %9.3fs %6.1fx  %s\n' "$1 + tracer --bug $2 (8-bit)" "$d" "$p" "$(echo "$d / $p" | bc -l)" "${line:0:90}"
}
tracer_case phong-positional gamma-twice
tracer_case diagnostic-close-attenuated attenuation-reversed
