#!/usr/bin/env python3
# A fake outside renderer for the "not expressible" protocol (docs/own-renderer.md):
#   refusing_renderer.py MODE SCENE.json OUT.pfm
# MODE
#   refuse           prints "adsx: not expressible: this renderer has no spot lights"
#                    after some noise on stderr, and exits 1
#   refuse-specular  refuses any scene with a highlight (a light and a material with a
#                    specular colour); draws the others (an all-zero PFM of the size)
#   fail             prints "cannot parse the scene" and exits 2: a crash, not a refusal
#   fail-quoting     exits 2 after a line that only quotes the protocol mid-line: a crash
#   nan              draws the scene with its top-left pixel's green NaN: bad output
import json
import struct
import sys

mode, scene_path, out = sys.argv[1], sys.argv[2], sys.argv[3]
scene = json.load(open(scene_path))


def refuse(reason, status):
    print("adsx: not expressible: " + reason, flush=True)
    sys.exit(status)


def has_highlight(s):
    lit = any(any(c != 0 for c in l["specular"]) for l in s["lights"])
    shiny = any(any(c != 0 for c in m["specular"]) for m in s["materials"].values())
    return lit and shiny


if mode == "refuse":
    print("loading " + scene_path, file=sys.stderr, flush=True)
    refuse("this renderer has no spot lights", 1)
if mode == "refuse-specular" and has_highlight(scene):
    refuse("this renderer draws no highlights", 0)
if mode == "fail":
    print("cannot parse the scene", flush=True)
    sys.exit(2)
if mode == "fail-quoting":
    print("note: 'adsx: not expressible: x' is what we would print", flush=True)
    sys.exit(2)
w, h = scene["image"]["width"], scene["image"]["height"]
values = [0.0] * (3 * w * h)
if mode == "nan":
    values[3 * w * (h - 1) + 1] = float("nan")  # rows bottom first: the top row is the last
with open(out, "wb") as f:
    f.write(b"PF\n%d %d\n-1.0\n" % (w, h))
    f.write(struct.pack("<%df" % (3 * w * h), *values))
