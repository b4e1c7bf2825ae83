#!/usr/bin/env bash
# diagnose.sh ADSX SRC: adsx diagnose as a user runs it (docs/mistakes.md). A mistake
# rendered with --mistake is named; two at once are both named; a B equal to the
# reference gets no diagnosis (exit 0); an error no mistake makes is "no known mistake";
# the JSON holds the ranked list. Then the textbook shaders with the interpolated normal
# left unnormalised, drawn by the opengl backend on the mesh it tessellates (recorded in
# its EXR): named as such through --scene-file of the analytic scene (skipped, 77, when
# OpenGL cannot run, unless ADSX_REQUIRE_RENDERERS=1).
set -u
adsx=$1; src=$2
scenes=$src/golden/scenes
dir=$(mktemp -d) || exit 1
trap 'rm -rf "$dir"' EXIT
. "$(dirname "$0")/steps.sh"

coarse=$scenes/mesh-coarse.json
expect 0 "" -- "$adsx" render "$coarse" -o "$dir/ref.exr"
expect 0 "" -- "$adsx" render "$coarse" --mistake no-renormalise -o "$dir/b.exr"
expect 1 'diagnosis: likely "interpolated normal not renormalised"' -- \
  "$adsx" diagnose "$dir/ref.exr" "$dir/b.exr" --scene-file "$coarse" -t mesh --json "$dir/d.json"
grep -qF '"outcome": "named"' "$dir/d.json" || fail "the JSON does not say named"
grep -qF '"id": "no-renormalise"' "$dir/d.json" || fail "the JSON does not rank no-renormalise"
# The negative control: B is the reference itself.
expect 0 "diagnosis: B matches the reference" -- "$adsx" diagnose "$dir/ref.exr" "$dir/ref.exr" --scene-file "$coarse"
# compare --scene-file says the same under its table.
expect 1 'diagnosis: likely "interpolated normal not renormalised"' -- \
  "$adsx" compare "$dir/ref.exr" "$dir/b.exr" --scene-file "$coarse" -t mesh

phong=$scenes/phong-positional.json
expect 0 "" -- "$adsx" render "$phong" -o "$dir/p.exr"
backlit=$scenes/backlit.json
expect 0 "" -- "$adsx" render "$backlit" -o "$dir/l.exr"
expect 0 "" -- "$adsx" render "$backlit" --mistake specular-not-gated --mistake gamma-twice -o "$dir/lb.exr"
expect 1 'likely two mistakes' 'specular not gated' 'sRGB encoding applied twice' -- \
  "$adsx" diagnose "$dir/l.exr" "$dir/lb.exr" --scene-file "$backlit" -t mesh
# Images of two sizes, and the wrong scene for the images, are refused, not diagnosed.
expect 3 "size" -- "$adsx" diagnose "$dir/p.exr" "$dir/ref.exr" --scene-file "$phong"
expect 3 "renders" -- "$adsx" diagnose "$dir/p.exr" "$dir/p.exr" --scene-file "$coarse"

shaders=$src/examples/shaders
tolerances=$dir/gl.json
echo '{"base": "mesh", "default": {"fail_percent": 0.05, "edge": "ignore"},
  "geometry": {"coverage_threshold": 0.25, "max_pixels": 16, "position_tolerance": true}}' > "$tolerances"
out=$("$adsx" run --backend opengl --shaders "$shaders/textbook.vert" "$shaders/mistakes/no-renormalise.frag" \
      "$phong" -o "$dir/gl.exr" --reference 2>&1); got=$?
if [ "$got" -eq 4 ]; then
  if [ "${ADSX_REQUIRE_RENDERERS:-0}" = 1 ]; then fail "opengl could not run"; fi
  echo "opengl cannot run here: shader steps skipped"; echo "$out"; exit 77
fi
[ "$got" -eq 0 ] || fail "run --shaders exited $got"
expect 1 'diagnosis: likely "interpolated normal not renormalised"' -- \
  "$adsx" diagnose "$dir/gl.reference.exr" "$dir/gl.exr" --scene-file "$phong" -t "$tolerances"
# The same from adsx run itself.
expect 0 ': fail' 'diagnosis: likely "interpolated normal not renormalised"' -- \
  "$adsx" run --backend opengl --shaders "$shaders/textbook.vert" "$shaders/mistakes/no-renormalise.frag" \
  "$phong" -o "$dir/gl2.exr" --reference --diagnose "$tolerances"
# and the correct shaders pass, with no diagnosis line.
expect 0 'compared with the reference under' -- "$adsx" run --backend opengl --shaders "$shaders/textbook.vert" "$shaders/phong.frag" \
  "$phong" -o "$dir/gl3.exr" --reference --diagnose "$tolerances"
grep -qF "diagnosis:" <<<"$out" && fail "a passing run got a diagnosis"
echo "diagnose: ok"
