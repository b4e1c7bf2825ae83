#!/usr/bin/env python3
"""course_test.py SRC BUILD: the course template and the class generator, without grading.

- templates/course/ is a copy of adsx's files where it says so (scenes, the sample
  solution's tracer.cpp) and sample-wrong differs from the solution by one marked line;
  its tolerance set has the values of golden/suite.json's tracer-8bit and opengl-float;
- tools/make_class.py makes the same class for the same seed, a reordered one for another,
  and keeps its expectations outside the class;
- autograder/make-zip.sh makes the zip Gradescope wants, the same bytes twice;
- autograder/run_autograder always leaves a results.json: adsx's own, or one saying why
  adsx wrote none (it failed; it ran past the time limit).
"""

import filecmp
import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
import zipfile

SRC, BUILD = sys.argv[1], sys.argv[2]
COURSE = os.path.join(SRC, "templates", "course")
failures = []


def check(condition, message):
    if not condition:
        failures.append(message)


def values(tolerance_set):
    """A suite tolerance set without its reasons: {"default/fail_percent": 0.05, ...}."""
    flat = {}

    def walk(node, path):
        if isinstance(node, dict) and set(node) == {"value", "reason"}:
            flat[path] = node["value"]
        elif isinstance(node, dict):
            for key, child in node.items():
                walk(child, f"{path}/{key}" if path else key)

    walk(tolerance_set, "")
    return flat


def tree_digest(folder):
    h = hashlib.sha256()
    for root, dirs, files in os.walk(folder):
        dirs.sort()
        for name in sorted(files):
            path = os.path.join(root, name)
            h.update(os.path.relpath(path, folder).encode() + b"\0")
            h.update(oct(os.stat(path).st_mode & 0o777).encode())
            with open(path, "rb") as f:
                h.update(hashlib.sha256(f.read()).digest())
    return h.hexdigest()


# --- the template's copies -------------------------------------------------------------
suite = json.load(open(os.path.join(COURSE, "golden", "suite.json")))
scenes = sorted(os.listdir(os.path.join(COURSE, "golden", "scenes")))
cased = sorted(os.path.basename(c["scene"]) for c in suite["cases"])
check(scenes == cased, f"the course's scenes {scenes} are not its cases' {cased}")
check(len(cased) == 6, f"{len(cased)} cases, not 6")
for s in scenes:
    check(filecmp.cmp(os.path.join(COURSE, "golden", "scenes", s), os.path.join(SRC, "golden", "scenes", s), shallow=False),
          f"templates/course/golden/scenes/{s} differs from golden/scenes/{s}")
tracer = os.path.join(SRC, "examples", "tracer", "tracer.cpp")
# adsx init --course writes the samples' tracer.cpp from the example's (the template
# holds no copy): the solution as it is, the wrong one with one line marked MISTAKE.
made = tempfile.mkdtemp(prefix="adsx-course-")
init = subprocess.run([os.path.join(BUILD, "adsx"), "init", "--course", os.path.join(made, "c")], capture_output=True, text=True)
check(init.returncode == 0, f"adsx init --course exited {init.returncode}: {init.stderr.strip()}")
INIT = os.path.join(made, "c")
if init.returncode == 0:
    check(filecmp.cmp(os.path.join(INIT, "sample-solution", "tracer.cpp"), tracer, shallow=False),
          "sample-solution/tracer.cpp differs from examples/tracer/tracer.cpp")
    solution = open(tracer).read().splitlines()
    wrong = open(os.path.join(INIT, "sample-wrong", "tracer.cpp")).read().splitlines()
    changed = [(a, b) for a, b in zip(solution, wrong) if a != b]
    check(len(solution) == len(wrong) and len(changed) == 1 and "MISTAKE" in changed[0][1],
          f"sample-wrong/tracer.cpp is not the tracer with one line marked MISTAKE: {len(changed)} lines differ")
    check(not os.path.exists(os.path.join(COURSE, "sample-solution", "tracer.cpp")),
          "templates/course holds a copy of the tracer (init writes it)")
for sample in ("sample-solution", "sample-wrong"):
    backend = json.load(open(os.path.join(COURSE, sample, "backend.json")))
    check(backend["command"][0] == "./raytracer" and "raytracer" in open(os.path.join(COURSE, sample, "build.sh")).read(),
          f"{sample}: build.sh does not build the program backend.json runs")

# --- the tolerances are golden/suite.json's ----------------------------------------------
golden_sets = json.load(open(os.path.join(SRC, "golden", "suite.json")))["tolerance_sets"]
course = suite["course"]
student = values(suite["tolerance_sets"][course["tolerances"]])
check(student == values(golden_sets["tracer-8bit"]), f"the course's set is not tracer-8bit: {student}")
float_part = {k: v for k, v in student.items() if not k.endswith("code_values")}
check(float_part == values(golden_sets["opengl-float"]), "the course's set without code_values is not opengl-float")
visibilities = {c.get("grade", {}).get("visibility", course.get("visibility", "visible")) for c in suite["cases"]}
check({"hidden", "after_due_date", "visible"} <= visibilities, f"visibilities {sorted(visibilities)}")
check(course["build"]["command"] == ["sh", "build.sh"], "the build command is not sh build.sh (make_class.py assumes it)")

with tempfile.TemporaryDirectory() as tmp:
    # --- make_class.py: deterministic, expectations beside the class -----------------------
    make = [sys.executable, os.path.join(SRC, "tools", "make_class.py"), BUILD]
    for name, seed in (("a", 1), ("b", 1), ("c", 2)):
        subprocess.run(make + [os.path.join(tmp, name), "--size", "20", "--seed", str(seed)], check=True,
                       stdout=subprocess.DEVNULL)
    check(tree_digest(os.path.join(tmp, "a")) == tree_digest(os.path.join(tmp, "b")), "seed 1 twice: different classes")
    check(open(os.path.join(tmp, "a.expected.json")).read() == open(os.path.join(tmp, "b.expected.json")).read(),
          "seed 1 twice: different expectations")
    ea = json.load(open(os.path.join(tmp, "a.expected.json")))["submissions"]
    ec = json.load(open(os.path.join(tmp, "c.expected.json")))["submissions"]
    check(len(ea) == 20 and sorted(os.listdir(os.path.join(tmp, "a"))) == [e["id"] for e in ea],
          "--size 20: not 20 folders, one per expectation")
    check([e["id"] for e in ea] != [e["id"] for e in ec], "seeds 1 and 2 made the same ids")
    check(sorted(e["kind"] for e in ea) == sorted(e["kind"] for e in ec), "seeds 1 and 2 made different kinds")
    for root, _, files in os.walk(os.path.join(tmp, "a")):
        check("expected.json" not in files and not any("expect" in f for f in files), f"{root}: an expectation inside")
    planted = [e for e in ea if e["kind"] == "planted"]
    check(planted and all(e["mistakes"] and set(e["named_in"]) <= set(e["exposed_by"]) for e in planted),
          "a planted submission without a mistake named where it is exposed")

    # --- make-zip.sh: Gradescope's layout, reproducible -------------------------------------
    deb = os.path.join(tmp, "adsx_0.0.0_amd64.deb")
    open(deb, "wb").write(b"not a real package")
    zips = []
    for name in ("1.zip", "2.zip"):
        subprocess.run(["sh", os.path.join(COURSE, "autograder", "make-zip.sh"), deb, os.path.join(tmp, name)],
                       check=True, stdout=subprocess.DEVNULL)
        zips.append(open(os.path.join(tmp, name), "rb").read())
    check(zips[0] == zips[1], "make-zip.sh twice: different zips")
    with zipfile.ZipFile(os.path.join(tmp, "1.zip")) as z:
        names = sorted(z.namelist())
        want = sorted(["setup.sh", "run_autograder", "adsx_0.0.0_amd64.deb", "golden/suite.json"] +
                      [f"golden/scenes/{s}" for s in scenes])
        check(names == want, f"the zip holds {names}")
        for script in ("setup.sh", "run_autograder"):
            check((z.getinfo(script).external_attr >> 16) & 0o111, f"{script} is not executable in the zip")

    # --- run_autograder: always a results.json ----------------------------------------------
    def autograde(adsx_script, timeout_s="30"):
        root = tempfile.mkdtemp(dir=tmp)
        stub = os.path.join(root, "stub-adsx")
        open(stub, "w").write("#!/bin/sh\n" + adsx_script)
        os.chmod(stub, 0o755)
        env = dict(os.environ, ADSX=stub, ADSX_AUTOGRADER_ROOT=root, ADSX_GRADE_TIMEOUT_S=timeout_s)
        done = subprocess.run(["bash", os.path.join(COURSE, "autograder", "run_autograder")], env=env,
                              capture_output=True, text=True)
        check(done.returncode == 0, f"run_autograder exited {done.returncode}")
        path = os.path.join(root, "results", "results.json")
        if not os.path.exists(path):
            failures.append(f"no results.json after {adsx_script!r}")
            return {}
        return json.load(open(path))

    own = autograde('echo \'{"score": 3, "tests": []}\' > "$ADSX_AUTOGRADER_ROOT/results/results.json"\n')
    check(own == {"score": 3, "tests": []}, f"adsx's own results.json replaced: {own}")
    broken = autograde('echo "adsx: error: bwrap: \\"quoted\\"\\tand a backslash \\\\"; exit 4\n')
    check(broken.get("score") == 0 and "exit status 4" in broken.get("output", "") and
          'bwrap: "quoted"' in broken.get("output", ""), f"after adsx failed: {broken}")
    slow = autograde("sleep 30\n", timeout_s="1")
    check(slow.get("score") == 0 and "did not finish within 1 s" in slow.get("output", ""), f"after a timeout: {slow}")

shutil.rmtree(made, ignore_errors=True)
if failures:
    print("\n".join("FAIL: " + f for f in failures))
    sys.exit(1)
print("course_test: template copies, tolerances, make_class determinism, the zip and run_autograder's fallback: ok")
