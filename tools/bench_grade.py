#!/usr/bin/env python3
"""bench_grade.py ADSX [--size N] [--runs R] [--jobs J]: what grading a class costs.

Makes a synthetic class (tools/make_class.py: the example tracer correct and with each
planted mistake, the textbook shaders, and the submissions that fail to build, crash,
hang, write garbage or copy) against the course template (templates/course: six
cases), then grades it whole with `adsx grade --jobs J`, sandboxed (the default) and,
in alternating rounds of the same run, with --no-sandbox (the peer: the same renders,
comparisons and diagnoses without bubblewrap). Prints the median wall time of R runs
of each, submissions per minute, and where the time goes (from each submission's
grade.json: builds, renders and comparisons, diagnoses), by outcome.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def grade(adsx, klass, out, jobs, extra):
    start = time.monotonic()
    run = subprocess.run([adsx, "grade", klass, "--suite", os.path.join(ROOT, "templates/course/golden/suite.json"),
                          "--out", out, "--jobs", str(jobs)] + extra,
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if run.returncode != 0:
        sys.exit(f"bench_grade: adsx grade exited {run.returncode}: {run.stderr.strip().splitlines()[-1:]}")
    return time.monotonic() - start


def where_time_goes(out):
    """Seconds summed over the class: build, render + compare, diagnosis; by outcome."""
    totals = {"build": 0.0, "render and compare": 0.0, "diagnosis": 0.0}
    outcomes, wall_by_outcome = {}, {}
    folder = os.path.join(out, "submissions")
    for sid in sorted(os.listdir(folder)):
        g = json.load(open(os.path.join(folder, sid, "grade.json")))
        totals["build"] += g["build_seconds"]
        for c in g["cases"]:
            totals["diagnosis"] += c["diagnosis_seconds"]
            totals["render and compare"] += c["seconds"] - c["diagnosis_seconds"]
        outcomes[g["outcome"]] = outcomes.get(g["outcome"], 0) + 1
        wall_by_outcome[g["outcome"]] = wall_by_outcome.get(g["outcome"], 0.0) + g["seconds"]
    return totals, outcomes, wall_by_outcome


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("adsx")
    p.add_argument("--size", type=int, default=200)
    p.add_argument("--runs", type=int, default=3)
    p.add_argument("--jobs", type=int, default=2)
    a = p.parse_args()
    adsx = os.path.abspath(a.adsx)
    build = os.path.dirname(adsx)
    with tempfile.TemporaryDirectory(prefix="adsx-bench-grade-") as work:
        klass = os.path.join(work, "class")
        subprocess.run([sys.executable, os.path.join(ROOT, "tools/make_class.py"), build, klass, "--size", str(a.size)],
                       check=True, stdout=subprocess.DEVNULL)
        n = len([d for d in os.listdir(klass) if not d.startswith(".")])
        times = {"sandboxed": [], "no sandbox": []}
        for r in range(a.runs):
            for name, extra in (("sandboxed", []), ("no sandbox", ["--no-sandbox"])):
                out = os.path.join(work, f"out-{name.replace(' ', '-')}-{r}")
                times[name].append(grade(adsx, klass, out, a.jobs, extra))
                print(f"run {r + 1}/{a.runs} {name}: {times[name][-1]:.1f} s", file=sys.stderr)
        cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
        print(f"{n} submissions, 6 cases each, --jobs {a.jobs}, {os.cpu_count()} cores ({cpu}), median of {a.runs} runs")
        base = statistics.median(times["no sandbox"])
        for name, t in times.items():
            m = statistics.median(t)
            print(f"  {name:11s} {m:7.1f} s  {60 * n / m:6.1f} submissions/min  x{m / base:.2f} of no sandbox"
                  f"  (runs: {', '.join(f'{x:.1f}' for x in t)})")
        totals, outcomes, wall = where_time_goes(os.path.join(work, f"out-sandboxed-{a.runs - 1}"))
        busy = sum(totals.values())
        print("  where the time goes (sandboxed, last run; seconds summed over submissions):")
        for k, v in totals.items():
            print(f"    {k:20s} {v:8.1f} s  {100 * v / busy:5.1f} %")
        print("  by outcome (submissions, seconds summed):")
        for k in sorted(outcomes):
            print(f"    {k:20s} {outcomes[k]:4d}  {wall[k]:8.1f} s  ({wall[k] / outcomes[k]:.1f} s each)")


if __name__ == "__main__":
    main()
