#!/usr/bin/env bash
# Times `adsx compare` against OpenImageIO's `idiff` on two 1024x1024 canonical EXRs
# (13 float channels: R G B A + ambient/diffuse/specular .R/.G/.B, zip compression).
# Usage: tools/bench_compare.sh [path/to/adsx] [runs]
#   adsx defaults to $ADSX or the first adsx found in build*/; runs defaults to 15.
# Uses hyperfine when installed, else N runs of each and their median.
# Prints both medians (seconds) and the ratio adsx / idiff (below 1: adsx is faster).
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
adsx=${1:-${ADSX:-}}
runs=${2:-15}
[[ -n "$adsx" ]] || adsx=$root/build/adsx  # the binary tools/setup.sh builds
[[ -x "$adsx" ]] || { echo "bench_compare: adsx binary not found (pass it as \$1)" >&2; exit 2; }
command -v idiff >/dev/null || { echo "bench_compare: idiff not installed" >&2; exit 2; }
command -v oiiotool >/dev/null || { echo "bench_compare: oiiotool not installed" >&2; exit 2; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
names="R,G,B,A,ambient.R,ambient.G,ambient.B,diffuse.R,diffuse.G,diffuse.B,specular.R,specular.G,specular.B"
coverage="R,G,B,A=1.0,ambient.R,ambient.G,ambient.B,diffuse.R,diffuse.G,diffuse.B,specular.R,specular.G,specular.B"
# A: uniform noise in every channel, full coverage. B: A plus gaussian noise (sigma 1e-3).
oiiotool --pattern noise:type=uniform:min=0:max=1:seed=1 1024x1024 13 --chnames "$names" \
  --ch "$coverage" -d float --compression zip -o "$work/a.exr"
oiiotool "$work/a.exr" --pattern noise:type=gaussian:mean=0:stddev=0.001:seed=2 1024x1024 13 \
  --add --chnames "$names" --ch "$coverage" -d float --compression zip -o "$work/b.exr"

adsx_cmd="$adsx compare $work/a.exr $work/b.exr --tolerances mesh -q"
idiff_cmd="idiff -q -fail 1e-4 -warn 1e-5 $work/a.exr $work/b.exr"

median_of_runs() {  # command → median wall time in seconds over $runs runs
  local times=()
  for ((i = 0; i < runs; ++i)); do
    local t0 t1
    t0=$(date +%s.%N)
    bash -c "$1" >/dev/null 2>&1 || true  # both exit non-zero on a failed comparison
    t1=$(date +%s.%N)
    times+=("$(echo "$t1 - $t0" | bc -l)")
  done
  printf '%s\n' "${times[@]}" | sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'
}

if command -v hyperfine >/dev/null; then
  hyperfine --warmup 2 --runs "$runs" -i --export-json "$work/h.json" "$adsx_cmd" "$idiff_cmd" >&2
  read -r t_adsx t_idiff < <(python3 -c 'import json,sys; r=json.load(open(sys.argv[1]))["results"]; print(r[0]["median"], r[1]["median"])' "$work/h.json")
  method="hyperfine median of $runs runs"
else
  bash -c "$adsx_cmd" >/dev/null 2>&1 || true  # warm the page cache
  t_adsx=$(median_of_runs "$adsx_cmd")
  t_idiff=$(median_of_runs "$idiff_cmd")
  method="median of $runs runs (date +%s.%N)"
fi
ratio=$(echo "$t_adsx / $t_idiff" | bc -l)
printf 'images: 2 x 1024x1024, 13 float channels, zip\n'
printf 'method: %s\n' "$method"
printf 'adsx compare median: %.4f s\n' "$t_adsx"
printf 'idiff        median: %.4f s\n' "$t_idiff"
printf 'ratio adsx/idiff:    %.3f\n' "$ratio"
