#!/bin/sh
# Regenerates docs/report.png: a 1400-wide headless-chromium screenshot of the HTML
# report of a full `adsx suite` run (all backends; POV-Ray and Blender must be installed).
# usage: tools/report_screenshot.sh [ADSX]   (default: build/adsx)
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
adsx=${1:-$root/build/adsx}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
ADSX_REQUIRE_RENDERERS=1 "$adsx" suite --out "$out" || { echo "adsx suite failed: see $out" >&2; exit 1; }
"$root/tools/screenshot.sh" "$out/index.html" "$out/report.png" 1400x1000 >/dev/null
mkdir -p "$root/docs"
cp "$out/report.png" "$root/docs/report.png"
echo "wrote $root/docs/report.png"
