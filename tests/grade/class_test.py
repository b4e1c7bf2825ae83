#!/usr/bin/env python3
"""class_test.py ADSX BUILD [--size N] [--seed S] [--jobs J] [--case-timeout T] [--keep DIR]

Grades a synthetic class (tools/make_class.py) end to end with `adsx grade` against the
course template (templates/course) and checks every submission against what
CLASS.expected.json says it must get:

- one gradebook row per submission, with the course's cases as columns and its maximum;
- the correct ones: every point;
- every case's points follow its verdicts (grade.json): a term's when it passes or warns,
  a whole case's when every term does;
- a planted mistake: on each case where golden/planted.json expects it named, the case
  loses points, the term examples/planted.json measured worst there fails, and the
  diagnosis names exactly the planted mistake(s), in grade.json and in the student's
  words in results.json;
- the failures: their outcome, their message, 0 for every case they could not do and full
  points for those they could (a renderer that hangs or crashes on one scene only);
- the copier: 0 sandboxed, and every point with --no-sandbox (the control: it does find
  adsx's images when nothing hides them);
- results.json: Gradescope's fields, its score the gradebook's total, its tests the cases
  with their visibility.

--case-timeout T grades with a copy of the course whose renders time out after T s (the
hanging submission costs four renders of T s). Prints one line per submission and
exits 1 listing every mismatch.
"""

import argparse
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

SRC = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TERMS = ("ambient", "diffuse", "specular", "combined", "coverage")


def case_points(course, case):
    """{term: points} of a per-term case, or a number for a case graded as a whole."""
    grade = case.get("grade", {})
    return grade.get("points", course["points"])


def case_max(points):
    return points if isinstance(points, (int, float)) else sum(points.values())


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("adsx")
    p.add_argument("build")
    p.add_argument("--size", type=int, default=15)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--case-timeout", type=float)
    p.add_argument("--keep", help="work here (kept) instead of a temporary folder")
    a = p.parse_args()
    if not shutil.which("bwrap"):
        if os.environ.get("ADSX_REQUIRE_RENDERERS") == "1":
            sys.exit("class_test: bwrap is missing (apt-get install bubblewrap)")
        print("class_test: skipped: adsx grade sandboxes submissions with bwrap (Debian package bubblewrap)")
        sys.exit(77)

    tmp = a.keep or tempfile.mkdtemp(prefix="adsx-class-")
    if a.keep:
        shutil.rmtree(tmp, ignore_errors=True)
        os.makedirs(tmp)
    course_dir = os.path.join(tmp, "course")
    shutil.copytree(os.path.join(SRC, "templates", "course", "golden"), os.path.join(course_dir, "golden"))
    suite_path = os.path.join(course_dir, "golden", "suite.json")
    suite = json.load(open(suite_path))
    if a.case_timeout:
        suite["course"]["timeout_s"] = a.case_timeout
        json.dump(suite, open(suite_path, "w"), indent=2)
    course = suite["course"]
    cases = [os.path.splitext(os.path.basename(c["scene"]))[0] for c in suite["cases"]]
    points = {n: case_points(course, c) for n, c in zip(cases, suite["cases"])}
    maxima = {n: case_max(points[n]) for n in cases}
    course_max = sum(maxima.values())

    class_dir = os.path.join(tmp, "class")
    subprocess.run([sys.executable, os.path.join(SRC, "tools", "make_class.py"), a.build, class_dir, "--size",
                    str(a.size), "--seed", str(a.seed), "--suite", suite_path], check=True)
    expected = json.load(open(class_dir + ".expected.json"))["submissions"]

    out = os.path.join(tmp, "out")
    start = time.monotonic()
    done = subprocess.run([a.adsx, "grade", class_dir, "--suite", suite_path, "--out", out, "--jobs", str(a.jobs)],
                          capture_output=True, text=True)
    seconds = time.monotonic() - start
    failures = []

    def check(condition, message):
        if not condition:
            failures.append(message)

    check(done.returncode == 0, f"adsx grade exited {done.returncode}: {done.stderr[-2000:]}")
    with open(os.path.join(out, "gradebook.csv"), newline="") as f:
        rows = list(csv.reader(f))
    header, rows = rows[0], rows[1:]
    # adsx orders a suite's cases by name (docs/suite.md).
    check(header == ["id", "total", "max"] + sorted(cases) + ["outcome", "message"], f"gradebook header {header}")
    book = {r[0]: dict(zip(header, r)) for r in rows}
    check(sorted(book) == sorted(e["id"] for e in expected),
          f"gradebook ids {sorted(book)} are not the class's {sorted(e['id'] for e in expected)}")

    def number(text):
        return float(text) if text not in ("", "-") else 0.0

    for e in expected:
        sid = e["id"]
        row = book.get(sid)
        if row is None:
            continue
        got = {c: number(row[c]) for c in cases}
        total = number(row["total"])
        where = f"{sid}: "
        check(number(row["max"]) == course_max, where + f"max {row['max']}, the course's is {course_max}")
        check(row["outcome"] == e["outcome"], where + f"outcome {row['outcome']!r}, expected {e['outcome']!r} ({row['message']})")
        check(abs(total - sum(got.values())) < 1e-9, where + f"total {total} is not the sum of its cases {got}")
        sub_dir = os.path.join(out, "submissions", sid)
        results_path = os.path.join(sub_dir, "results.json")
        results = json.load(open(results_path)) if os.path.exists(results_path) else None
        check(results is not None, where + "no results.json")
        results = results or {}
        text = json.dumps(results)
        grade_json = os.path.join(sub_dir, "grade.json")
        grade = json.load(open(grade_json)) if os.path.exists(grade_json) else {}
        grade_cases = {c["name"]: dict(c, terms={t["component"]: t for t in c.get("terms", [])})
                       for c in grade.get("cases", [])}
        # The points follow the verdicts: a term's when it passes or warns, a whole case's when
        # every term does (docs/grading.md).
        for c, g in grade_cases.items():
            passing = {t: v["verdict"] in ("pass", "warn") for t, v in g["terms"].items()}
            if isinstance(points.get(c), dict):
                for t, v in g["terms"].items():
                    want = points[c].get(t, 0) if passing[t] else 0
                    check(v.get("points") == want, where + f"{c}: {t} {v.get('verdict')} earned {v.get('points')}, not {want}")
            elif c in points and g.get("outcome") == "ok":
                want = maxima[c] if all(passing.values()) else 0
                check(g.get("points") == want, where + f"{c}: {g.get('points')} points as a whole, not {want}")
            check(g.get("points") == got.get(c), where + f"{c}: grade.json {g.get('points')}, gradebook {got.get(c)}")
        if "message" in e:
            check(e["message"] in row["message"] or e["message"] in text,
                  where + f"neither the gradebook's message nor results.json mentions {e['message']!r}: {row['message']!r}")
        if e["points"] == "full":
            check(got == maxima, where + f"not every point: {got}")
        elif e["points"] == "zero":
            check(total == 0 and not any(got.values()), where + f"points where it should have none: {got}")
        for c in e.get("zero_cases", []):
            check(got[c] == 0, where + f"{c}: {got[c]} points for a case it could not do")
        for c in e.get("full_cases", []):
            check(got[c] == maxima[c], where + f"{c}: {got[c]} of {maxima[c]} for a case it draws right")
        if e["kind"] == "planted":
            check(total < course_max, where + "a planted mistake with every point")
            # golden/planted.json's cases (checked by ctest -L planted), not every scene
            # examples/planted.json lists: some of its measurements predate scene changes.
            for c in e["named_in"]:
                check(got[c] < maxima[c], where + f"{c}: every point on a scene that exposes the mistake")
                worst = e["worst_term"][c]
                verdict = grade_cases.get(c, {}).get("terms", {}).get(worst, {}).get("verdict")
                check(verdict == "fail", where + f"{c}: {worst}, the term examples/planted.json measured worst, is {verdict}")
            diagnosed = {c: sorted(g.get("diagnosed", [])) for c, g in grade_cases.items()}
            tests = {t.get("name"): t for t in results.get("tests", [])}
            for c, ids in e["named_in"].items():
                check(diagnosed.get(c) == ids, where + f"{c}: diagnosed {diagnosed.get(c)}, golden/planted.json names {ids}")
                feedback = tests.get(c, {}).get("output", "")
                check("What adsx sees:" in feedback, where + f"{c}: no diagnosis in the student's feedback")
        # Gradescope's side: the score, one test per case with its visibility.
        if results:
            check(abs(results.get("score", -1) - total) < 1e-9, where + f"results.json score {results.get('score')} ≠ {total}")
            tests = results.get("tests", [])
            if e["outcome"] in ("graded", "partly graded"):
                check([t.get("name") for t in tests] == sorted(cases), where + f"results.json tests {[t.get('name') for t in tests]}")
                for t in tests:
                    want = (suite["cases"][cases.index(t["name"])].get("grade", {}).get("visibility")
                            or course.get("visibility", "visible")) if t.get("name") in cases else None
                    check(t.get("visibility") == want, where + f"{t.get('name')}: visibility {t.get('visibility')}, course says {want}")
                    check(t.get("max_score") == maxima.get(t.get("name")), where + f"{t.get('name')}: max_score {t.get('max_score')}")

    # The control: the copier, graded without the sandbox, finds adsx's images.
    copiers = [e["id"] for e in expected if e["kind"] == "copier"]
    if copiers:
        control = os.path.join(tmp, "control")
        os.makedirs(control)
        shutil.copytree(os.path.join(class_dir, copiers[0]), os.path.join(control, copiers[0]), symlinks=True)
        cdone = subprocess.run([a.adsx, "grade", control, "--suite", suite_path, "--out", os.path.join(tmp, "control-out"),
                                "--no-sandbox"], capture_output=True, text=True)
        with open(os.path.join(tmp, "control-out", "gradebook.csv"), newline="") as f:
            crow = list(csv.DictReader(f))
        ctotal = number(crow[0]["total"]) if crow else -1
        check(cdone.returncode == 0 and ctotal == course_max,
              f"control: the copier unsandboxed got {ctotal} of {course_max}: the sandboxed 0 proves nothing ({cdone.stderr[-500:]})")

    for e in expected:
        row = book.get(e["id"], {})
        print(f"{e['id']:50s} {row.get('total', '?'):>5s}/{row.get('max', '?'):<3s} {row.get('outcome', 'NO ROW'):15s} "
              f"{row.get('message', '')[:70]}")
    print(f"class_test: {len(expected)} submissions graded in {seconds:.1f} s (--jobs {a.jobs}); "
          f"{len(failures)} mismatch(es); work in {tmp}")
    if failures:
        print("\n".join("FAIL: " + f for f in failures))
        sys.exit(1)
    if not a.keep:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
