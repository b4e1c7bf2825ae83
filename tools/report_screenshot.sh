#!/bin/sh
# Regenerates docs/report.png: a 1400-wide headless-chromium screenshot of the HTML
# report of a full `adsx suite` run (all backends; POV-Ray and Blender must be installed).
# usage: tools/report_screenshot.sh [ADSX]   (default: build/adsx)
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
adsx=${1:-$root/build/adsx}
out=$(mktemp -d)
profile=$(mktemp -d)
trap 'rm -rf "$out" "$profile"' EXIT
ADSX_REQUIRE_RENDERERS=1 "$adsx" suite --out "$out" || { echo "adsx suite failed: see $out" >&2; exit 1; }
chromium --headless --no-sandbox --disable-gpu --disable-background-networking \
  --disable-component-update --disable-sync --no-first-run --user-data-dir="$profile" \
  --screenshot="$out/report.png" --window-size=1400,1000 "file://$out/index.html" >/dev/null 2>&1
[ -s "$out/report.png" ] || { echo "chromium wrote no screenshot" >&2; exit 1; }
mkdir -p "$root/docs"
cp "$out/report.png" "$root/docs/report.png"
echo "wrote $root/docs/report.png"
