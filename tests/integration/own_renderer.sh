#!/usr/bin/env bash
# own_renderer.sh ADSX SRC TRACER: the steps of docs/own-renderer.md, as a user types them.
# The example tracer through its backend file (run --reference, then compare) passes and
# a planted half-strength highlight fails on specular with the right attribution; the
# example Phong shaders (run --shaders) pass and a reflect() sign error fails on
# specular. The shader half is skipped (77) when OpenGL cannot run here, unless
# ADSX_REQUIRE_RENDERERS=1. The example backend files name build/examples/adsx-tracer;
# their copies here name TRACER, so that any build directory works.
set -u
adsx=$1; src=$2; tracer=$3
scene=$src/golden/scenes/phong-positional.json
dir=$(mktemp -d) || exit 1
trap 'rm -rf "$dir"' EXIT
# backend_file EXAMPLE: a copy of the example backend file that runs $tracer.
backend_file() {
  local copy=$dir/$(basename "$1")
  sed -E "s|\"[./]*build/examples/adsx-tracer\"|\"$tracer\"|" "$1" >"$copy"
  grep -qF "\"$tracer\"" "$copy" || { echo "FAILED: $1 names no build/examples/adsx-tracer"; exit 1; }
  echo "$copy"
}
. "$(dirname "$0")/steps.sh"

expect 0 "reference: $dir/mine.reference.exr" -- \
  "$adsx" run --backend "$(backend_file "$src/examples/tracer/tracer.json")" "$scene" -o "$dir/mine.exr" --reference
expect 0 "compared in sRGB 8-bit code values" "verdict: PASS" -- \
  "$adsx" compare "$dir/mine.reference.exr" "$dir/mine.exr" --tolerances mesh --scene-file "$scene"
expect 0 "" -- "$adsx" run --backend "$(backend_file "$src/examples/tracer/bugs/half-specular.json")" "$scene" -o "$dir/bug.exr"
expect 1 "fail specular:" "specular ×0.5" "verdict: FAIL" -- \
  "$adsx" compare "$dir/mine.reference.exr" "$dir/bug.exr" --tolerances mesh --scene-file "$scene"
grep -qF "fail ambient" <<<"$out" && fail "ambient blamed for a specular mistake"
# The renderer's own PNGs (the scratch directory keeps them) are compared directly.
expect 0 "compared in sRGB 8-bit code values" "verdict: PASS" -- \
  "$adsx" compare "$dir/mine.reference.exr" "$dir/mine.exr.example-tracer/combined/out.png" --tolerances mesh
expect 1 "fail combined:" "specular ×0.5" -- \
  "$adsx" compare "$dir/mine.reference.exr" "$(echo "$dir"/bug.exr.*/combined/out.png)" --tolerances mesh

shaders=$src/examples/shaders
out=$("$adsx" run --backend opengl --shaders "$shaders/textbook.vert" "$shaders/phong.frag" "$scene" \
      -o "$dir/gl.exr" --reference 2>&1); got=$?
if [ "$got" -eq 4 ]; then
  if [ "${ADSX_REQUIRE_RENDERERS:-0}" = 1 ]; then fail "opengl could not run"; fi
  echo "opengl cannot run here: shader steps skipped"; echo "$out"; exit 77
fi
[ "$got" -eq 0 ] || fail "run --shaders exited $got"
expect 0 "verdict:" -- "$adsx" compare "$dir/gl.reference.exr" "$dir/gl.exr" --tolerances mesh
grep -qF "verdict: FAIL" <<<"$out" && fail "the textbook Phong shaders fail"
expect 0 "" -- "$adsx" run --backend opengl --shaders "$shaders/textbook.vert" "$shaders/mistakes/reflect-sign.frag" \
  "$scene" -o "$dir/gl-bad.exr"
expect 1 "fail specular:" "verdict: FAIL" -- \
  "$adsx" compare "$dir/gl.reference.exr" "$dir/gl-bad.exr" --tolerances mesh
grep -qF "fail diffuse" <<<"$out" && fail "diffuse blamed for a reflect() sign error"
echo "own-renderer steps: ok"
