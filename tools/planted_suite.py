#!/usr/bin/env python3
"""Writes golden/planted.json, the planted-mistakes suite, from examples/planted.json.

Every planted backend file of the manifest, on (up to --per-entry of) its exposing
scenes, diagnostic scenes first: a known disagreement (any lighting component may fail,
one must) whose diagnosis must name exactly the entry's catalogue ids.
A scene exposes an entry when both hold:
  - the manifest measured the planted renderer failing clearly there while its correct
    example passes (tests/integration/planted.py --select);
  - adsx's own render of each of the entry's mistakes is named there by the diagnosis
    (`adsx mistakes --table`, "named"): the scene can tell the mistake from every other
    hypothesis. Where it cannot, the honest answer is "cannot tell", not a name.
Aliases of another entry (the same renderer under an old name) are left out.
Usage: tools/planted_suite.py ADSX [--per-entry N] (default 3; 0 for every scene)."""
import argparse
import json
import os
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ALIASES = {"examples/tracer/bugs/no-spot.json", "examples/shaders/mistakes/ungated-specular.json",
           # flips the normal with the fixed view vector too: more than the catalogue entry
           "examples/shaders/mistakes/viewer-at-infinity-gouraud.json"}


def scene_name(path):
    return os.path.splitext(os.path.basename(path))[0]


def self_test(adsx, scenes, tolerances, eight_bit):
    """The (mistake, scene) pairs whose own render the diagnosis names under the renderer's
    tolerances (adsx mistakes --table; an 8-bit renderer's renders as its pictures)."""
    command = [adsx, "mistakes", "--tolerances", os.path.join(ROOT, tolerances)] + (["--eight-bit"] if eight_bit else [])
    table = subprocess.run(command + ["--table"] + [os.path.join(ROOT, s) for s in scenes],
                           check=True, capture_output=True, text=True).stdout
    rows = [line.split("|")[1:-1] for line in table.splitlines() if line.startswith("| ")]
    header = [c.strip() for c in rows[0]]
    named = set()
    for row in rows[1:]:
        if not row[0].strip().startswith("`"):
            continue
        mistake = row[0].strip().strip("`")
        for name, cell in zip(header[1:], row[1:]):
            if cell.strip().startswith("named"):
                named.add((mistake, name))
    return named


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("adsx")
    parser.add_argument("--per-entry", type=int, default=3)
    args = parser.parse_args()
    manifest = json.load(open(os.path.join(ROOT, "examples/planted.json")))
    all_scenes = sorted({s for e in manifest["entries"] for s in e["scenes"]})
    named = {kind: self_test(args.adsx, all_scenes, manifest["tolerances"][kind], kind == "tracer")
             for kind in ("tracer", "opengl")}
    cases = {}  # scene → backends
    for e in manifest["entries"]:
        if e["backend"] in ALIASES or not e["scenes"]:
            continue
        kind = "opengl" if e["backend"].startswith("examples/shaders/") else "tracer"
        scenes = [s for s in e["scenes"] if all((m, scene_name(s)) in named[kind] for m in e["mistakes"])]
        scenes = sorted(scenes, key=lambda s: (0 if "/diagnostic-" in s else 1, s))
        if args.per_entry > 0:
            scenes = scenes[: args.per_entry]
        tolerances = "opengl-float" if kind == "opengl" else "tracer-8bit"
        for scene in scenes:
            cases.setdefault(scene, {})["../" + e["backend"]] = {
                "tolerances": tolerances,
                "expect": "known disagreement",
                "reason": "a planted mistake: " + " and ".join(e["mistakes"]),
                "components": ["ambient", "diffuse", "specular", "combined"],
                "diagnosis": sorted(e["mistakes"]),
            }
    suite = {
        "adsx_suite": 1,
        "description": "The planted mistakes (examples/planted.json, made by tools/planted_suite.py): each planted "
                       "renderer must fail where the manifest measured it failing, and the diagnosis must name "
                       "its mistake (docs/mistakes.md).",
        "tolerance_sets_from": "suite.json",
        "cases": [{"scene": os.path.relpath(os.path.join(ROOT, s), os.path.join(ROOT, "golden")),
                   "backends": cases[s]} for s in sorted(cases)],
    }
    with open(os.path.join(ROOT, "golden/planted.json"), "w") as out:
        json.dump(suite, out, indent=2, ensure_ascii=False)
        out.write("\n")
    print("golden/planted.json: %d cases, %d units" % (len(cases), sum(len(b) for b in cases.values())))


if __name__ == "__main__":
    main()
