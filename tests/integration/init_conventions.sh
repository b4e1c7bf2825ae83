#!/usr/bin/env bash
# init_conventions.sh ADSX SOURCE_DIR: `adsx init --conventions` (docs/install.md,
# docs/model.md "Conventions"): every scene of the new project adopts them, with the
# textbook profile the shaders are the book's chapter-7 ones, and the project's suite
# passes out of the box: the reference, the example tracer (which follows a scene's
# conventions) and, when OpenGL can run, the book's shader. Refusals name the option.
set -u
adsx=$(realpath "$1"); src=$(realpath "$2")
dir=$(mktemp -d "${TMPDIR:-/tmp}/adsx-init-conventions-XXXXXX")
fail() { echo "init_conventions: $*" >&2; echo "kept $dir" >&2; exit 1; }
unset CI

"$adsx" init "$dir/book" --conventions textbook > "$dir/book.log" 2>&1 || fail "init: $(cat "$dir/book.log")"
grep -qF 'every scene adopts the conventions "textbook" (textbook; shaders/phong.frag is the book' "$dir/book.log" ||
  fail "init does not say what the scenes adopt: $(cat "$dir/book.log")"
n=0
for scene in "$dir"/book/golden/scenes/*.json; do
  out=$("$adsx" validate "$scene" 2>&1) || fail "$scene does not load: $out"
  grep -qF ", conventions textbook)" <<<"$out" || fail "$scene adopts no textbook: $out"
  n=$((n + 1))
done
[ "$n" -ge 10 ] || fail "only $n scenes"
cmp -s "$dir/book/shaders/phong.frag" "$src/examples/shaders/chapter7/phong.frag" ||
  fail "the project's phong.frag is not the book's chapter-7 shader"

cd "$dir/book"
"$adsx" suite --backends reference,backends/my-renderer.json --out "$dir/book-out" > "$dir/suite.log" 2>&1 ||
  fail "the textbook project's suite fails: $(tail -20 "$dir/suite.log")"
"$adsx" suite --backends backends/my-shaders.json --out "$dir/book-gl" > "$dir/gl.log" 2>&1
rc=$?
if [ $rc -eq 77 ]; then
  [ "${ADSX_REQUIRE_RENDERERS:-0}" = 1 ] && fail "opengl could not run"
  echo "init_conventions: opengl cannot run here, the shader case skipped"
elif [ $rc -ne 0 ]; then
  fail "the book's shader fails the textbook project: $(tail -20 "$dir/gl.log")"
fi

# Ids and a profile, comma-separated: an array in each scene; adsx's shader is kept.
"$adsx" init "$dir/gl" --conventions gl-fixed-function,specular-times-ndotl > "$dir/gl-init.log" 2>&1 ||
  fail "init gl: $(cat "$dir/gl-init.log")"
grep -qF '"conventions": ["gl-fixed-function","specular-times-ndotl"],' "$dir/gl/golden/scenes/blinn-phong.json" ||
  fail "no conventions array in the scene: $(head -3 "$dir/gl/golden/scenes/blinn-phong.json")"
cmp -s "$dir/gl/shaders/phong.frag" "$src/examples/shaders/phong.frag" || fail "adsx's phong.frag was replaced"
grep -qF "follows adsx's default model: make it follow them" "$dir/gl-init.log" || fail "$(cat "$dir/gl-init.log")"

# A catalogue entry that is no convention: exit 3, naming the option and why; no project.
"$adsx" init "$dir/bad" --conventions textbook,gamma-twice > "$dir/bad.log" 2>&1
rc=$?
[ $rc -eq 3 ] || fail "bad conventions: exit $rc"
grep -qF -- '--conventions: "gamma-twice" is a mistake of the catalogue that cannot be a convention: what a writer does to the image file' "$dir/bad.log" ||
  fail "$(cat "$dir/bad.log")"
[ ! -e "$dir/bad" ] || fail "a refused init left a folder"
rm -rf "$dir"
echo "init_conventions: ok"
