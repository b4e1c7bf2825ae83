#!/bin/sh
# A screenshot of a local HTML page by headless Chromium, for the docs' pictures and the
# report tests: the first WIDTHxHEIGHT pixels (the viewport, as a screen shows it; default
# 1920x1080), scrollbars hidden, after the page has loaded. A fresh profile each run, no
# network services, at most ADSX_SCREENSHOT_TIMEOUT seconds (default 60).
# usage: tools/screenshot.sh PAGE.html OUT.png [WIDTHxHEIGHT]
# Exit 0 with OUT.png written; 1 when chromium is missing, fails or writes nothing (one
# line on stderr); 2 for a usage error.
set -u
me=screenshot.sh
[ $# -ge 2 ] && [ $# -le 3 ] || { echo "usage: $me PAGE.html OUT.png [WIDTHxHEIGHT]" >&2; exit 2; }
page=$1 png=$2 size=${3:-1920x1080}
case $size in  # digits x digits, neither starting with 0 (the shell alone: no grep needed)
  *[!0-9x]* | x* | *x | *x*x* | 0* | *x0*) size_ok= ;;
  *x*) size_ok=1 ;;
  *) size_ok= ;;
esac
[ -n "$size_ok" ] || { echo "$me: size \"$size\": expected WIDTHxHEIGHT, e.g. 1920x1080" >&2; exit 2; }
[ -f "$page" ] || { echo "$me: $page: no such file" >&2; exit 2; }
browser=$(command -v chromium || command -v chromium-browser || true)
[ -n "$browser" ] || { echo "$me: chromium not found (apt-get install chromium)" >&2; exit 1; }
url="file://$(cd "$(dirname "$page")" && pwd)/$(basename "$page")"
work=$(mktemp -d) || exit 1
trap 'rm -rf "$work"' EXIT
# Chromium writes the file itself: to a scratch name, so a failed run leaves no OUT.png.
timeout "${ADSX_SCREENSHOT_TIMEOUT:-60}" "$browser" --headless --no-sandbox --disable-gpu \
  --hide-scrollbars --disable-background-networking --disable-component-update --disable-sync \
  --no-first-run --user-data-dir="$work/profile" --window-size="$(echo "$size" | tr x ,)" \
  --screenshot="$work/shot.png" "$url" >"$work/log" 2>&1
rc=$?
if [ $rc -eq 124 ]; then echo "$me: chromium took more than ${ADSX_SCREENSHOT_TIMEOUT:-60} s on $page" >&2; exit 1; fi
[ -s "$work/shot.png" ] || { echo "$me: chromium (exit $rc) wrote no screenshot of $page: $(tail -n 1 "$work/log")" >&2; exit 1; }
mv "$work/shot.png" "$png" 2>/dev/null || cp "$work/shot.png" "$png" 2>/dev/null || { echo "$me: cannot write $png" >&2; exit 1; }
echo "wrote $png ($size)"
