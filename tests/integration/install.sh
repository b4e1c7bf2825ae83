#!/usr/bin/env bash
# install.sh BUILD_DIR: adsx installed works on its own (docs/install.md).
#  1. cmake --install to a temporary prefix: the files of the layout are there, and the
#     installed binary loads its plugin from the prefix, never from the build tree;
#  2. from an empty folder: adsx init demo && cd demo && adsx suite passes, and
#     adsx compare --html (the OpenImageIO plugin) writes its report;
#  3. the built-in suite from share/adsx, with the installed example tracer;
#  4. the Debian package: its files, its computed Depends, its Recommends, and the binary
#     unpacked from it runs.
set -u
build=$(realpath "$1")
dir=$(mktemp -d "${TMPDIR:-/tmp}/adsx-install-XXXXXX")
fail() { echo "install: $*" >&2; echo "kept $dir" >&2; exit 1; }
prefix=$dir/prefix

cmake --install "$build" --prefix "$prefix" > "$dir/install.log" 2>&1 || fail "cmake --install: $(tail -3 "$dir/install.log")"
for f in bin/adsx lib/adsx/libadsx_oiio.so lib/adsx/adsx-tracer share/adsx/golden/suite.json \
         share/adsx/golden/scenes/blinn-phong.json share/adsx/golden/images/blinn-phong/reference.exr \
         share/adsx/templates/project/golden/suite.json share/adsx/examples/tracer/tracer.json \
         share/doc/adsx/README.md share/doc/adsx/docs/install.md share/bash-completion/completions/adsx; do
  [ -e "$prefix/$f" ] || fail "not installed: $f"
done
[ -x "$build/adsx-gl" ] && { [ -x "$prefix/lib/adsx/adsx-gl" ] || fail "not installed: lib/adsx/adsx-gl"; }
adsx=$prefix/bin/adsx
"$adsx" version > "$dir/version.log" 2>&1 || fail "adsx version: $(cat "$dir/version.log")"
grep -q "(plugin $prefix/lib/adsx/libadsx_oiio.so)" "$dir/version.log" ||
  fail "the installed binary's plugin is not the installed one: $(cat "$dir/version.log")"
[ "$("$adsx" --version)" = "$(head -1 "$dir/version.log")" ] || fail "--version: $("$adsx" --version)"
bash -n "$prefix/share/bash-completion/completions/adsx" || fail "the completion script does not parse"

mkdir "$dir/empty" && cd "$dir/empty"
"$adsx" init demo > "$dir/init.log" 2>&1 || fail "init: $(cat "$dir/init.log")"
grep -q "\"$prefix/lib/adsx/adsx-tracer\"" demo/backends/my-renderer.json || fail "my-renderer.json does not run the installed tracer"
cd demo
"$adsx" suite > "$dir/suite.log" 2>&1 || fail "adsx suite in the new project: $(tail -5 "$dir/suite.log")"
grep -q "^suite: $dir/empty/demo/golden/suite.json" "$dir/suite.log" || fail "suite's first line: $(head -1 "$dir/suite.log")"
grep -q "my-renderer PASS" "$dir/suite.log" || fail "the renderer's units did not pass: $(cat "$dir/suite.log")"
"$adsx" run --backend reference golden/scenes/blinn-phong.json -o ref.exr > /dev/null 2>&1 || fail "run"
"$adsx" compare ref.exr ref.exr --html report.html > "$dir/compare.log" 2>&1 || fail "compare --html: $(cat "$dir/compare.log")"
grep -q "<html" report.html || fail "compare --html wrote no report"
"$adsx" init . > "$dir/again.log" 2>&1; rc=$?
[ $rc -eq 3 ] && grep -q "exists and is not empty" "$dir/again.log" || fail "init into a full folder: exit $rc: $(cat "$dir/again.log")"

cd "$dir/empty"
"$adsx" suite --suite builtin --filter blinn-phong --backends "reference,$prefix/share/adsx/examples/tracer/tracer.json" \
  --out builtin > "$dir/builtin.log" 2>&1 || fail "the built-in suite: $(tail -5 "$dir/builtin.log")"
grep -q "^suite: $prefix/share/adsx/golden/suite.json (builtin)" "$dir/builtin.log" ||
  fail "builtin's first line: $(head -1 "$dir/builtin.log")"

# The Debian package.
(cd "$build" && cpack -G DEB -B "$dir/pkg" > "$dir/cpack.log" 2>&1) || fail "cpack: $(tail -5 "$dir/cpack.log")"
deb=$(ls "$dir"/pkg/adsx_*.deb 2>/dev/null | head -1)
[ -n "$deb" ] || fail "cpack made no .deb"
depends=$(dpkg-deb -f "$deb" Depends)
for lib in libc6 libstdc++6 libopenexr libpng16 libopenimageio; do
  grep -q "$lib" <<<"$depends" || fail "Depends lacks $lib: $depends"
done
recommends=$(dpkg-deb -f "$deb" Recommends)
for p in povray blender libgl1-mesa-dri; do grep -q "$p" <<<"$recommends" || fail "Recommends lacks $p: $recommends"; done
dpkg-deb -c "$deb" > "$dir/contents.txt"
for f in ./usr/bin/adsx ./usr/lib/adsx/libadsx_oiio.so ./usr/share/adsx/golden/suite.json \
         ./usr/share/bash-completion/completions/adsx ./usr/share/doc/adsx/README.md; do
  grep -q " $f\$" "$dir/contents.txt" || fail "the package lacks $f"
done
dpkg-deb -x "$deb" "$dir/unpacked"
"$dir/unpacked/usr/bin/adsx" version > "$dir/deb-version.log" 2>&1 || fail "the packaged adsx: $(cat "$dir/deb-version.log")"
grep -q "(plugin $dir/unpacked/usr/lib/adsx/libadsx_oiio.so)" "$dir/deb-version.log" ||
  fail "the packaged binary's plugin: $(cat "$dir/deb-version.log")"
rm -rf "$dir"
echo "install: ok"
