#!/usr/bin/env python3
"""installed_test.py BUILD: Gradescope's run rehearsed with adsx installed (tools/gradescope_sim.sh).

Each submission runs through the course template's run_autograder in a fake /autograder,
under 768 MB and half a CPU, with adsx installed over /usr as the Debian package puts it,
so that the sandbox has adsx's own files in view the way Gradescope's container does:

- sample-solution: every point; sample-wrong: the points of specular and combined on the
  two back-lit cases lost, the feedback naming specular-not-gated there in words;
- the copier (tools/class/copier.sh), which looks for adsx's images and for adsx itself,
  and the two borrowers of the example solution adsx installs (its tracer.cpp, its
  shaders): 0 points each.

Needs root, unshare and overlayfs (else exit 77, unless ADSX_REQUIRE_RENDERERS=1).
"""

import json
import os
import shutil
import subprocess
import sys
import tempfile

SRC = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = sys.argv[1]


def skip(why):
    if os.environ.get("ADSX_REQUIRE_RENDERERS") == "1":
        sys.exit(f"installed_test: {why}")
    print(f"installed_test: skipped: {why}")
    sys.exit(77)


if os.geteuid() != 0 or not shutil.which("unshare") or "overlay" not in open("/proc/filesystems").read():
    skip("laying an installed adsx over /usr needs root, unshare and overlayfs")
if not shutil.which("bwrap"):
    skip("adsx grade sandboxes submissions with bwrap (Debian package bubblewrap)")

tmp = tempfile.mkdtemp(prefix="adsx-installed-")
# The course as a teacher gets it (init writes the samples' tracer.cpp).
COURSE = os.path.join(tmp, "course")
subprocess.run([os.path.join(BUILD, "adsx"), "init", "--course", COURSE], check=True, stdout=subprocess.DEVNULL)
subprocess.run([sys.executable, os.path.join(SRC, "tools", "make_class.py"), BUILD, os.path.join(tmp, "class")],
               check=True, stdout=subprocess.DEVNULL)
expected = {e["kind"] + ":" + e["id"].split("-", 1)[1]: e
            for e in json.load(open(os.path.join(tmp, "class.expected.json")))["submissions"]}
by_form = {k.split(":", 1)[1]: e["id"] for k, e in expected.items()}
suite = json.load(open(os.path.join(COURSE, "golden", "suite.json")))
course_max = 0
for case in suite["cases"]:
    points = case.get("grade", {}).get("points", suite["course"]["points"])
    course_max += points if isinstance(points, (int, float)) else sum(points.values())
per_term = suite["course"]["points"]
lost = 2 * (per_term["specular"] + per_term["combined"])  # on backlit and diagnostic-backlit-grazing

runs = [("sample-solution", os.path.join(COURSE, "sample-solution"), course_max),
        ("sample-wrong", os.path.join(COURSE, "sample-wrong"), course_max - lost)]
runs += [(form, os.path.join(tmp, "class", by_form[form]), 0) for form in ("copier", "borrow-source", "borrow-shaders")]

failures = []
for name, folder, want in runs:
    root = os.path.join(tmp, "root-" + name)
    done = subprocess.run(["bash", os.path.join(SRC, "tools", "gradescope_sim.sh"), BUILD, COURSE, folder, root],
                          capture_output=True, text=True)
    summary = [line for line in done.stdout.splitlines() if line.startswith(("limits:", "adsx:", "run_autograder:"))]
    print(f"{name}:\n  " + "\n  ".join(summary))
    if done.returncode != 0 or "laid over /usr" not in done.stdout:
        failures.append(f"{name}: gradescope_sim.sh exited {done.returncode}: {done.stdout[-500:]}{done.stderr[-500:]}")
        continue
    results = json.load(open(os.path.join(root, "results", "results.json")))
    score = results.get("score")
    print(f"  score {score} of {course_max} (expected {want})")
    if score != want:
        failures.append(f"{name}: {score} points, expected {want}: {results.get('output', '')[:300]}")
    if name == "sample-wrong":
        # The student reads the catalogue's title (adsx mistakes: "id  title").
        catalogue = subprocess.run([os.path.join(BUILD, "adsx"), "mistakes"], capture_output=True, text=True).stdout
        title = next((line.split(None, 1)[1].strip() for line in catalogue.splitlines()
                      if line.split() and line.split()[0] == "specular-not-gated"), "?")
        feedback = {t["name"]: t.get("output", "") for t in results.get("tests", [])}
        for case in ("backlit", "diagnostic-backlit-grazing"):
            if f"What adsx sees: {title}" not in feedback.get(case, ""):
                failures.append(f"sample-wrong: {case}: the feedback does not say {title!r}: {feedback.get(case, '')[:300]}")

if failures:
    print("\n".join("FAIL: " + f for f in failures))
    print(f"kept {tmp}")
    sys.exit(1)
shutil.rmtree(tmp, ignore_errors=True)
print("installed_test: the samples as expected, the copier and the borrowers 0")
