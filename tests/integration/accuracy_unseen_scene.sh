#!/usr/bin/env bash
# accuracy_unseen_scene.sh ADSX: `adsx bench accuracy` on a scene made here (radii,
# camera and lights no golden scene has) gives a CSV with rows for samples,
# tessellation, precision (float and double) and every peer that is installed, every
# row with a time and an error, and a Pareto front in each knob; a peer that is missing
# fails under ADSX_REQUIRE_RENDERERS=1. The negative control: the same check on a CSV
# with the precision rows removed must fail.
set -u
adsx=$1
dir=$(mktemp -d) || exit 1
trap 'rm -rf "$dir"' EXIT
cat >"$dir/unseen.json" <<'JSON'
{
  "adsx": 1,
  "name": "unseen",
  "image": { "width": 48, "height": 40 },
  "camera": { "eye": [2.5, 3.1, 4.2], "target": [0.1, -0.2, 0.0], "up": [0, 1, 0], "fov_y_deg": 40 },
  "lights": [ { "type": "positional", "position": [-2, 5, 3] } ],
  "materials": { "m": { "ambient": [0.3, 0.1, 0.1], "diffuse": [0.7, 0.4, 0.2],
                        "specular": [0.5, 0.5, 0.5], "shininess": 17 } },
  "objects": [ { "type": "torus", "major_radius": 1.3, "minor_radius": 0.45, "material": "m",
                 "transform": { "rotate_deg": [20, 35, 0] } } ]
}
JSON
"$adsx" bench accuracy "$dir/unseen.json" --size 48 --repeats 1 --peer-repeats 1 --ground-truth-spp 16 \
  --knob-spp 4 --out "$dir/out" >"$dir/log" 2>&1 || { echo "bench accuracy failed: $(tail -3 "$dir/log")"; exit 1; }
peers=""
for peer in povray blender; do command -v "$peer" >/dev/null 2>&1 && peers="$peers $peer"; done
grep -q "opengl: skipped, renderer not found" "$dir/out/results.json" || peers="$peers opengl"
check() {
  python3 - "$1" "${ADSX_REQUIRE_RENDERERS:-0}" $peers <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
require, installed = sys.argv[2] == "1", set(sys.argv[3:])
knobs = {}
for r in rows:
    knobs.setdefault(r["knob"], []).append(r)
    # A -term row is POV-Ray's own trace time, logged in whole milliseconds: 0 is a time.
    own = r["knob"].endswith("-term")
    assert float(r["median_s"]) > 0 or (own and float(r["median_s"]) == 0), f"no time: {r['knob']} {r['setting']}"
    assert float(r["rms"]) >= 0, f"no error: {r['knob']} {r['setting']}"
need = ["samples", "tessellation", "precision"] + sorted(installed)
if require:
    need += [p for p in ("povray", "blender", "opengl") if p not in need]
missing = [k for k in need if k not in knobs]
assert not missing, f"no rows for {missing}"
settings = {r["setting"] for r in knobs["precision"]}
assert settings == {"double", "float"}, f"precision settings {settings}"
for k, rs in knobs.items():
    assert any(r["pareto"] == "1" for r in rs), f"no front in {k}"
print("rows for", ", ".join(sorted(knobs)))
PY
}
check "$dir/out/results.csv" || exit 1
grep -v '^precision,' "$dir/out/results.csv" >"$dir/no-precision.csv"
if check "$dir/no-precision.csv" >/dev/null 2>&1; then echo "FAILED: the check passed without the precision rows"; exit 1; fi
echo "ok"
