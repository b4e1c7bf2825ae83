#!/usr/bin/env python3
"""Regenerates the side-by-side table of docs/numerics.md ("adsx and POV-Ray on the same
rays"): runs the stability corpus (build/adsx_stability_tests, 10^5 rays per family,
against the __float128 oracle), has it dump the first 2000 rays of each family with the
oracle's first root, answers those rays with `adsx trace`, `adsx trace --backend povray`
and `adsx trace --backend povray --povray-sturm`, and classifies each answer against the
oracle: miss, false hit, or wrong depth (|dt|·|d| > 1e-9·(R + r)).

Usage: tools/numerics_table.py [BUILD_DIR]   (default build/). Needs povray on PATH for
the POV-Ray columns (they read "not run" otherwise).
"""
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
build = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "build"))
adsx = os.path.join(build, "adsx")
doc = os.path.join(root, "docs", "numerics.md")
begin, end = "<!-- numerics-table:begin -->", "<!-- numerics-table:end -->"
depth_tolerance = 1e-9  # the acceptance bar of tests/stability, in units of R + r


def run_corpus(dump_dir):
    env = dict(os.environ, ADSX_STABILITY_DUMP=dump_dir)
    out = subprocess.run([os.path.join(build, "adsx_stability_tests")], env=env,
                         capture_output=True, text=True, check=True).stdout
    families = {}
    pattern = r"family (.+?): rays (\d+), misses (\d+), false (\d+), wrong (\d+), max \|dt\|/S (\S+), fallback (\S+)%"
    for m in re.finditer(pattern, out):
        families[m.group(1)] = dict(rays=int(m.group(2)), misses=int(m.group(3)),
                                    false=int(m.group(4)), wrong=int(m.group(5)),
                                    max=float(m.group(6)), fallback=float(m.group(7)))
    return families


def stem(family):
    return "".join(c if c.isalnum() or c == "." else "_" for c in family)


def classify(rays_file, oracle_file, answers):
    rays = [list(map(float, l.split())) for l in open(rays_file) if l.strip()]
    truth = [l.strip() for l in open(oracle_file) if l.strip()]
    stats = dict(rays=len(rays), misses=0, false=0, wrong=0, max=0.0)
    for ray, want, got in zip(rays, truth, answers):
        R, r, dx, dy, dz = ray[0], ray[1], ray[5], ray[6], ray[7]
        scale = math.sqrt(dx * dx + dy * dy + dz * dz) / (R + r)
        hit = got.startswith("hit")
        if want == "miss":
            stats["false"] += hit
            continue
        if not hit:
            stats["misses"] += 1
            continue
        err = abs(float(got.split()[1]) - float(want)) * scale
        stats["max"] = max(stats["max"], err)
        stats["wrong"] += err > depth_tolerance
    return stats


def trace(rays_file, *extra):
    out = subprocess.run([adsx, "trace", rays_file, *extra], capture_output=True, text=True,
                         timeout=600)
    if out.returncode != 0:
        return None, out.stderr.strip().splitlines()[-1] if out.stderr else "failed"
    return out.stdout.splitlines(), ""


def cell(stats):
    if stats is None:
        return "not run"
    return "%d/%d/%d, %.1e" % (stats["misses"], stats["false"], stats["wrong"], stats["max"])


def main():
    dump = tempfile.mkdtemp(prefix="adsx-numerics-")
    try:
        families = run_corpus(dump)
        have_povray = shutil.which("povray") is not None
        rows = []
        for family, full in families.items():
            rays_file = os.path.join(dump, stem(family) + ".rays")
            oracle_file = os.path.join(dump, stem(family) + ".oracle")
            if not os.path.exists(rays_file):
                continue
            columns = {}
            for name, extra in (("adsx", ()), ("povray", ("--backend", "povray")),
                                ("sturm", ("--backend", "povray", "--povray-sturm"))):
                if name != "adsx" and not have_povray:
                    columns[name] = None
                    continue
                answers, why = trace(rays_file, *extra)
                columns[name] = classify(rays_file, oracle_file, answers) if answers else None
                if answers is None:
                    print("numerics_table: %s %s: %s" % (family, name, why), file=sys.stderr)
            sample = columns["adsx"]["rays"] if columns["adsx"] else 0
            rows.append("| %s | %d: %d/%d/%d, %.1e, fallback %.2f%% | %d | %s | %s | %s |" % (
                family, full["rays"], full["misses"], full["false"], full["wrong"], full["max"],
                full["fallback"], sample, cell(columns["adsx"]), cell(columns["povray"]),
                cell(columns["sturm"])))
        table = "\n".join([
            begin,
            "Cells read misses/false hits/wrong depths, then the largest |dt|·|d|/(R + r) among",
            "the hits. *Corpus*: adsx's `torus_roots` on every ray of the family (10^5) against",
            "the oracle. The last three columns answer the same first %d rays of each family" % 2000,
            "through `adsx trace` (first hit), POV-Ray's `trace()` with its closed-form solver and",
            "with `sturm`; a depth is wrong beyond 1e-9·(R + r).",
            "",
            "| family | adsx corpus: rays: m/f/w, max, fallback | sample rays | adsx trace | POV-Ray | POV-Ray sturm |",
            "|---|---|---|---|---|---|",
            *rows,
            end])
        text = open(doc).read()
        if begin in text and end in text:
            text = text[:text.index(begin)] + table + text[text.index(end) + len(end):]
        else:
            text += "\n## adsx and POV-Ray on the same rays\n\nRegenerated by `tools/numerics_table.py`.\n\n" + table + "\n"
        open(doc, "w").write(text)
        print(table)
    finally:
        shutil.rmtree(dump, ignore_errors=True)


if __name__ == "__main__":
    main()
