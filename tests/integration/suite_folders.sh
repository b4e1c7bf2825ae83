#!/usr/bin/env bash
# suite_folders.sh ADSX SOURCE_DIR: `adsx suite` and `adsx golden` use the nearest
# golden/suite.json above the current folder, say so on their first line, and never
# touch another folder's goldens: two projects made by `adsx init`, and adsx's own.
set -u
adsx=$(realpath "$1"); src=$(realpath "$2")
dir=$(mktemp -d "${TMPDIR:-/tmp}/adsx-suite-folders-XXXXXX")
fail() { echo "suite_folders: $*" >&2; echo "kept $dir" >&2; exit 1; }
# A checksum of every file under a folder (names and contents).
tree_sum() { (cd "$1" && find . -type f -print0 | sort -z | xargs -0 md5sum | md5sum); }
unset CI  # golden update is refused under CI

"$adsx" init "$dir/a" > /dev/null || fail "init a"
"$adsx" init "$dir/b" > /dev/null || fail "init b"
(cd "$dir/a" && "$adsx" golden update --backend reference > "$dir/a.log" 2>&1) || fail "update a: $(tail -3 "$dir/a.log")"
[ -f "$dir/a/golden/images/blinn-phong/reference.exr" ] || fail "a's golden was not written in a/golden/images"
a_before=$(tree_sum "$dir/a")
own_before=$(tree_sum "$src/golden")

# From a subfolder of b: b's suite, named on the first line.
cd "$dir/b/golden/scenes"
"$adsx" suite --backends reference --out "$dir/b-out" > "$dir/b.log" 2>&1 || fail "suite in b: $(tail -3 "$dir/b.log")"
first=$(head -1 "$dir/b.log")
[ "$first" = "suite: $dir/b/golden/suite.json (the nearest golden/suite.json)" ] || fail "first line: $first"
"$adsx" golden update --backend reference > "$dir/bu.log" 2>&1 || fail "update b: $(tail -3 "$dir/bu.log")"
[ "$(head -1 "$dir/bu.log")" = "suite: $dir/b/golden/suite.json (the nearest golden/suite.json)" ] ||
  fail "golden update's first line: $(head -1 "$dir/bu.log")"
[ -f "$dir/b/golden/images/phong-positional/reference.exr" ] || fail "b's golden was not written in b/golden/images"
"$adsx" golden check --backend reference > "$dir/bc.log" 2>&1 || fail "check b: $(tail -3 "$dir/bc.log")"
# One golden per case of the project (adsx init's suite.json), each of the reference.
cases=$(grep -c '"scene":' "$dir/b/golden/suite.json")
grep -q "golden check: pass ($cases goldens in $dir/b/golden/images)" "$dir/bc.log" || fail "check b: $(tail -1 "$dir/bc.log")"

# Negative control: writing into a's store from b is refused, with exit 3.
"$adsx" golden update --backend reference --images "$dir/a/golden/images" > "$dir/bad.log" 2>&1
rc=$?
[ $rc -eq 3 ] || fail "update into a's folder exited $rc, expected 3"
grep -q "is outside the suite's folder $dir/b/golden" "$dir/bad.log" || fail "refusal: $(cat "$dir/bad.log")"

[ "$(tree_sum "$dir/a")" = "$a_before" ] || fail "a's files changed"
[ "$(tree_sum "$src/golden")" = "$own_before" ] || fail "adsx's own goldens changed"

# No suite anywhere above: a one-line error naming the folder, exit 3.
mkdir -p "$dir/none" && cd "$dir/none"
# (Skipped when a folder above the temporary one holds a golden/suite.json.)
"$adsx" suite --out "$dir/none-out" > "$dir/none.log" 2>&1
rc=$?
if ! grep -q "^suite: " "$dir/none.log"; then
  [ $rc -eq 3 ] && grep -q "no golden/suite.json in $dir/none or any folder above it" "$dir/none.log" ||
    fail "no suite: exit $rc: $(cat "$dir/none.log")"
fi
# adsx init . into the empty current folder: the project lands in it.
mkdir -p "$dir/here" && cd "$dir/here"
"$adsx" init . > "$dir/here.log" 2>&1 || fail "init .: $(cat "$dir/here.log")"
[ -f "$dir/here/golden/suite.json" ] && [ -f "$dir/here/backends/my-renderer.json" ] || fail "init . left no project in the folder"
[ -z "$(ls -A "$dir" | grep '^\.tmp-')" ] || fail "init left a temporary folder: $(ls -A "$dir")"
"$adsx" suite --backends reference --out "$dir/here-out" > /dev/null 2>&1 || fail "suite in the project made by init ."
rm -rf "$dir"
echo "suite_folders: ok"
