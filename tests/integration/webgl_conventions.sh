#!/usr/bin/env bash
# webgl_conventions.sh ADSX SRC: the webgl backend draws a scene's conventions (here the
# textbook's one-sided normal, with the camera inside the tube, where it shows) as the
# reference does: within webgl-float. Before its shaders read ADSX_ONE_SIDED it failed.
set -u
adsx=$1; src=$2
dir=$(mktemp -d "${TMPDIR:-/tmp}/adsx-webgl-conv-XXXXXX"); trap 'rm -rf "$dir"' EXIT
command -v chromium > /dev/null || {
  [ "${ADSX_REQUIRE_RENDERERS:-}" = 1 ] && { echo "webgl_conventions: chromium is missing"; exit 1; }
  echo "webgl_conventions: skipped: chromium is not installed"; exit 77; }
python3 - "$src/golden/suite.json" "$dir/tol.json" << 'PY'
import json, sys
def plain(n):
    if isinstance(n, dict) and set(n) == {"value", "reason"}: return n["value"]
    return {k: plain(v) for k, v in n.items()} if isinstance(n, dict) else n
t = plain(json.load(open(sys.argv[1]))["tolerance_sets"]["webgl-float"]); t["name"] = "webgl-float"
json.dump(t, open(sys.argv[2], "w"))
PY
"$adsx" run --backend webgl "$src/tests/scenes/textbook-inside-tube.json" -o "$dir/w.exr" --reference > "$dir/run.log" 2>&1 ||
  { echo "webgl_conventions: run failed: $(tail -1 "$dir/run.log")"; exit 1; }
"$adsx" compare "$dir/w.reference.exr" "$dir/w.exr" --tolerances "$dir/tol.json" > "$dir/cmp.log" 2>&1 ||
  { echo "webgl_conventions: FAILED: $(tail -3 "$dir/cmp.log")"; exit 1; }
echo "webgl_conventions: ok: $(tail -1 "$dir/cmp.log")"
