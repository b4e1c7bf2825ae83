#!/usr/bin/env bash
# golden_rerender.sh ADSX SRC: `adsx golden check --rerender` on blinn-phong's opengl
# golden, whose bits depend on the CPU (llvmpipe): the committed golden is the same bits
# on this machine, and the message names both machines; with the webgl backend's render
# of the scene in its place (the negative control: other bits, within the tolerance) it
# says how many pixels differ; with another scene's golden in its place the check fails.
# Exit 77 without a working OpenGL, unless ADSX_REQUIRE_RENDERERS=1.
set -u
adsx=$1; src=$2
dir=$(mktemp -d "${TMPDIR:-/tmp}/adsx-rerender-XXXXXX")
trap 'rm -rf "$dir"' EXIT
fail() { echo "golden_rerender: FAILED: $*" >&2; exit 1; }
mkdir -p "$dir/images" && cp -r "$src/golden/images/blinn-phong" "$dir/images/"
check() {  # check NAME: the check of the store as it is now; $out, $rc
  out=$("$adsx" golden check --suite "$src/golden/suite.json" --images "$dir/images" --rerender \
    --backend opengl --filter blinn-phong --scratch "$dir/$1" 2>&1); rc=$?
}
check committed
if grep -q "renderer missing" <<< "$out"; then
  [ "${ADSX_REQUIRE_RENDERERS:-}" = 1 ] && fail "OpenGL is missing: $out"
  echo "golden_rerender: skipped: no working OpenGL (Mesa's EGL and llvmpipe)"; exit 77
fi
[ $rc -eq 0 ] || fail "the committed golden: exit $rc: $out"
grep -qE "re-render: the same bits \(golden made on .+; here .+\(family [0-9]+ model [0-9]+\)" <<< "$out" ||
  fail "the committed golden: $out"
cp "$dir/images/blinn-phong/webgl.exr" "$dir/images/blinn-phong/opengl.exr"
check other_bits
[ $rc -eq 0 ] || fail "webgl's render in its place: exit $rc: $out"
grep -qE "re-render: [0-9]+ pixels differ, within the tolerance" <<< "$out" || fail "webgl's render in its place: $out"
cp "$src/golden/images/phong-positional/opengl.exr" "$dir/images/blinn-phong/opengl.exr"
check other_scene
[ $rc -eq 1 ] || fail "another scene's golden in its place: exit $rc: $out"
echo "golden_rerender: ok"
