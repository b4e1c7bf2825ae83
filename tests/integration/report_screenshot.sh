#!/bin/sh
# The suite's HTML report renders in a real browser: `adsx suite --backends reference`,
# then a headless chromium screenshot (tools/screenshot.sh) that must not be blank, and
# an index.html with the grid, the matrix and at least one <img> whose file exists. Exit
# 77 (skip) without chromium unless ADSX_REQUIRE_RENDERERS=1.
# usage: report_screenshot.sh ADSX [PNG_TO_KEEP]
set -u
adsx=$1
keep=${2:-}
browser=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$browser" ]; then
  if [ "${ADSX_REQUIRE_RENDERERS:-}" = 1 ]; then echo "chromium not found" >&2; exit 1; fi
  echo "chromium not found: skipped"; exit 77
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$adsx" suite --suite builtin --backends reference --filter 'blinn-phong' --out "$out" >/dev/null 2>&1
rc=$?
[ $rc -eq 0 ] || { echo "adsx suite exited $rc" >&2; exit 1; }
html=$out/index.html
grep -q '<table' "$html" || { echo "no matrix table in $html" >&2; exit 1; }
grep -q '<table class="adsx-grid" id="suite-grid">' "$html" || { echo "no at-a-glance grid in $html" >&2; exit 1; }
grep -q 'blinn-phong' "$html" || { echo "the matrix does not name the case" >&2; exit 1; }
# Every <img src> must exist, and there must be one.
imgs=$(grep -o '<img[^>]*src="[^"]*"' "$html" | sed 's/.*src="\([^"]*\)"/\1/')
[ -n "$imgs" ] || { echo "no <img> in $html" >&2; exit 1; }
for src in $imgs; do
  case $src in /*) f=$src ;; *) f=$out/$src ;; esac
  [ -f "$f" ] || { echo "missing image $src" >&2; exit 1; }
done
png=$out/screenshot.png
"$(dirname "$0")/../../tools/screenshot.sh" "$html" "$png" 1400x1000 >/dev/null || exit 1
[ -s "$png" ] || { echo "no screenshot" >&2; exit 1; }
# Not blank: some channel's min and max differ across the page.
stats=$(oiiotool --stats "$png" 2>&1)
echo "$stats" | awk '/Min:/{for(i=2;i<=NF;i++) min[i]=$i} /Max:/{for(i=2;i<=NF;i++) if($i!=min[i]) d=1} END{exit d?0:1}' \
  || { echo "blank screenshot: $stats" >&2; exit 1; }
[ -z "$keep" ] || cp "$png" "$keep"
echo "report screenshot ok"
