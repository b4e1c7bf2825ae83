#!/usr/bin/env python3
"""planted_pairs.py ADSX SRC TRACER [tracer|opengl]

Do the planted mistakes of examples/planted.json look alike? For every two planted
renderers of one kind (and the correct example), the scenes of the manifest where their
combined images differ: by more than 4 code values on at least 20 pixels (the tracer's
8-bit PNGs, rendered directly from the scene and mesh `adsx export` writes), or by more
than 0.01 on at least 20 pixels (the shaders, `adsx run --out-dir`, the R, G, B channels).
Prints the pairs that no scene tells apart. Needs oiiotool. Not a test: a measurement
(docs/own-renderer.md, section 6).
"""
import itertools
import json
import os
import re
import subprocess
import sys
import tempfile


def differ(a, b, threshold, pixels):
    out = subprocess.run(["oiiotool", "--fail", str(threshold), "--warn", str(threshold), a, b, "--diff"],
                         capture_output=True, text=True).stdout
    m = re.search(r"(\d+) pixels \([^)]*\) over", out)
    return bool(m) and int(m.group(1)) >= pixels


def main(argv):
    adsx, src, tracer = (os.path.abspath(a) for a in argv[1:4])
    kind = argv[4] if len(argv) > 4 else "tracer"
    manifest = json.load(open(os.path.join(src, "examples/planted.json"), encoding="utf-8"))
    entries = [e for e in manifest["entries"] if ("/shaders/" in e["backend"]) == (kind == "opengl")]
    scenes = sorted({s for e in entries for s in e["scenes"]})
    work = tempfile.mkdtemp(prefix="adsx-planted-pairs-")
    images = {}
    if kind == "tracer":
        runs = {os.path.basename(e["backend"])[:-5]: json.load(open(os.path.join(src, e["backend"])))["command"]
                for e in entries}
        runs = {k: c[c.index("--bug") + 1] for k, c in runs.items()}
        runs["correct"] = None
        for s in scenes:
            n = os.path.basename(s)[:-5]
            d = os.path.join(work, n)
            subprocess.run([adsx, "export", "--to", os.path.join(src, "examples/tracer/tracer.json"),
                            os.path.join(src, s), "-o", d], capture_output=True, check=True)
            for k, bug in runs.items():
                out = os.path.join(d, k + ".png")
                subprocess.run([tracer, f"{d}/{n}.json", f"{d}/{n}.obj", out] + (["--bug", bug] if bug else []),
                               check=True)
                images[(k, s)] = out
        threshold = 4.5 / 255
    else:
        runs = {os.path.basename(e["backend"])[:-5]: os.path.join(src, e["backend"]) for e in entries}
        for c in sorted({e["correct"] for e in entries}):
            runs["correct:" + os.path.basename(c)[:-5]] = os.path.join(src, c)
        for k, b in runs.items():
            d = os.path.join(work, k)
            subprocess.run([adsx, "run", "--backend", b] + [os.path.join(src, s) for s in scenes] + ["--out-dir", d],
                           capture_output=True)
            for s in scenes:
                exr = os.path.join(d, os.path.basename(s)[:-5] + ".exr")
                if os.path.exists(exr):
                    rgb = exr[:-4] + ".rgb.exr"
                    subprocess.run(["oiiotool", exr, "--ch", "R,G,B", "-o", rgb], capture_output=True)
                    images[(k, s)] = rgb
        threshold = 0.01
    alike = []
    pairs = list(itertools.combinations(runs, 2))
    for a, b in pairs:
        if not any((a, s) in images and (b, s) in images and differ(images[(a, s)], images[(b, s)], threshold, 20)
                   for s in scenes):
            alike.append((a, b))
    print(f"{kind}: {len(runs)} renderers, {len(scenes)} scenes, {len(pairs)} pairs; alike on every scene:")
    for a, b in alike:
        print(f"  {a} ~ {b}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
