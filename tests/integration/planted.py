#!/usr/bin/env python3
"""planted.py ADSX SRC TRACER [--entry BACKEND] [--explore OUT.json SCENE...]

The negative controls of examples/planted.json: every planted mistake of the example
tracer and the textbook shaders must FAIL `adsx compare` on each scene the manifest says
exposes it, and the correct example (the entry's "correct" backend file) must PASS there.

  --entry BACKEND   check only that the manifest entry of that backend file (as written
                    in the manifest, e.g. examples/tracer/bugs/gamma-twice.json) fails on
                    its scenes
  --correct BACKEND check only that the correct example BACKEND passes on every scene of
                    the entries that name it
  (neither: both halves for every entry)
  --explore OUT.json SCENE...
                    no assertions: judge every manifest entry (and every correct example)
                    on every SCENE and write the table (the measurement behind the manifest)
  --select TABLE.json...
                    rewrite the manifest's "scenes" and "measured" from explored tables:
                    the scenes where the entry fails clearly (CLEAR below) and its
                    correct example passes

The example backend files name build/examples/adsx-tracer; the copies made here name
TRACER, so that any build directory works (as own_renderer.sh). Entries that need OpenGL
are skipped (exit 77 when nothing else ran) when adsx-gl cannot get a context, unless
ADSX_REQUIRE_RENDERERS=1.
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

SKIP = 77
# "Fails clearly": the worst failing component is this far off (8-bit images: code
# values; float images: linear units), on at least this many failing pixels.
CLEAR = {"tracer": (4.0, 20), "opengl": (0.01, 20)}


def worst_of(report):
    """The failing (else the worst) component of an adsx-compare-report: name, max error, failing pixels."""
    comps = report["comparisons"][0]["components"]
    best = None
    for c in comps:
        m = c["judged"]["max"] if c.get("judged") else None
        err = m["error"] if m else 0.0
        key = (c["verdict"] == "fail", err)
        if best is None or key > best[0]:
            best = (key, {"component": c["component"], "verdict": c["verdict"], "max_error": err,
                          "fail_pixels": c["judged"]["fail_pixels"] if c.get("judged") else 0})
    return best[1] if best else None


class Judge:
    def __init__(self, adsx, src, tracer, work):
        self.adsx, self.src, self.tracer, self.work = adsx, src, tracer, work
        self.count = 0
        self.gl = None  # unknown until an opengl backend runs

    def backend_file(self, rel):
        """The backend file to run: tracer files copied with TRACER named, others in place."""
        path = os.path.join(self.src, rel)
        text = open(path, encoding="utf-8").read()
        if "adsx-tracer" not in text:
            return path
        copy = os.path.join(self.work, rel.replace("/", "_"))
        new = re.sub(r'"[./]*build/examples/adsx-tracer"', json.dumps(self.tracer), text)
        if new == text:
            raise SystemExit(f"FAILED: {rel} names no build/examples/adsx-tracer")
        with open(copy, "w", encoding="utf-8") as f:
            f.write(new)
        return copy

    def judge(self, backend_rel, scene_rel, tolerances_rel):
        """Run the backend on the scene and compare with the reference's render of what it drew."""
        self.count += 1
        out = os.path.join(self.work, f"run{self.count}.exr")
        run = subprocess.run([self.adsx, "run", "--backend", self.backend_file(backend_rel),
                              os.path.join(self.src, scene_rel), "-o", out, "--reference"],
                             capture_output=True, text=True)
        if run.returncode != 0:
            return {"run_exit": run.returncode, "message": (run.stdout + run.stderr).strip().splitlines()[-1:]}
        report = out + ".compare.json"
        cmp = subprocess.run([self.adsx, "compare", out[:-4] + ".reference.exr", out, "--tolerances",
                              os.path.join(self.src, tolerances_rel), "--json", report],
                             capture_output=True, text=True)
        if cmp.returncode not in (0, 1):
            return {"run_exit": 0, "compare_exit": cmp.returncode, "message": cmp.stderr.strip().splitlines()[-1:]}
        r = json.load(open(report, encoding="utf-8"))
        failing = [c["component"] for c in r["comparisons"][0]["components"] if c["verdict"] == "fail"]
        attribution = [l for l in cmp.stdout.splitlines() if l.startswith("attribution:")]
        return {"run_exit": 0, "compare_exit": cmp.returncode, "verdict": r["verdict"], "failing": failing,
                "worst": worst_of(r), "attribution": attribution[0] if attribution else None}

    def gl_available(self, result):
        return not (result.get("run_exit") == 4)


def is_gl(src, backend_rel):
    return json.load(open(os.path.join(src, backend_rel), encoding="utf-8")).get("backend") == "opengl"


def select(src, tables):
    path = os.path.join(src, "examples/planted.json")
    manifest = json.load(open(path, encoding="utf-8"))
    table = {}
    for t in tables:
        for b, row in json.load(open(t, encoding="utf-8")).items():
            table.setdefault(b, {}).update(row)
    for e in manifest["entries"]:
        kind = "opengl" if is_gl(src, e["backend"]) else "tracer"
        least, pixels = CLEAR[kind]
        row, ok = table.get(e["backend"], {}), table.get(e["correct"], {})
        scenes, measured = [], {}
        for s, r in row.items():
            if s in e.get("excluded_scenes", []):  # the entry's "note" says why
                continue
            if ok.get(s, {}).get("compare_exit") != 0 or r.get("compare_exit") != 1:
                continue
            w = r["worst"]
            if w["verdict"] != "fail" or w["max_error"] < least or w["fail_pixels"] < pixels:
                continue
            scenes.append(s)
            measured[s] = {"failing": r["failing"], "worst": w["component"], "max_error": round(w["max_error"], 6),
                           "fail_pixels": w["fail_pixels"]}
        e["scenes"], e["measured"] = scenes, measured
    with open(path, "w", encoding="utf-8") as f:
        f.write(json.dumps(manifest, indent=1, ensure_ascii=False) + "\n")
    return 0


def main(argv):
    if len(argv) < 4:
        print(__doc__)
        return 2
    adsx, src, tracer = (os.path.abspath(a) for a in argv[1:4])
    rest = argv[4:]
    only = None
    explore = None
    correct_only = None
    if rest[:1] == ["--entry"]:
        only = rest[1]
    elif rest[:1] == ["--correct"]:
        correct_only = rest[1]
    elif rest[:1] == ["--explore"]:
        explore = (rest[1], rest[2:])
    elif rest[:1] == ["--select"]:
        return select(src, rest[1:])
    manifest = json.load(open(os.path.join(src, "examples/planted.json"), encoding="utf-8"))
    entries = [e for e in manifest["entries"] if (only is None or e["backend"] == only)
               and (correct_only is None or e["correct"] == correct_only)]
    kind = os.environ.get("PLANTED_KIND")  # --explore: only "tracer" or only "opengl" entries
    if kind:
        entries = [e for e in entries if is_gl(src, e["backend"]) == (kind == "opengl")]
    if not entries:
        print(f"FAILED: no manifest entry for {only or correct_only}")
        return 1
    require = os.environ.get("ADSX_REQUIRE_RENDERERS", "0") == "1"
    work = tempfile.mkdtemp(prefix="adsx-planted-")
    j = Judge(adsx, src, tracer, work)
    try:
        if explore:
            table = {}
            out_path, scenes = explore
            correct = sorted({e["correct"] for e in entries})
            for b in correct + [e["backend"] for e in entries]:
                tol = manifest["tolerances"]["opengl" if is_gl(src, b) else "tracer"]
                tol = next((e.get("tolerances", tol) for e in entries if e["backend"] == b), tol)
                for s in scenes:
                    table.setdefault(b, {})[s] = j.judge(b, s, tol)
                    print(b, s, json.dumps(table[b][s]), flush=True)
            with open(out_path, "w", encoding="utf-8") as f:
                json.dump(table, f, indent=1, ensure_ascii=False)
            return 0
        problems, checked, skipped = [], 0, 0
        correct_seen = {}
        for e in entries:
            gl = is_gl(src, e["backend"])
            tol = e.get("tolerances", manifest["tolerances"]["opengl" if gl else "tracer"])
            if not e["scenes"]:
                continue  # planted, but no scene exposes it (its "note" says why)
            for s in e["scenes"]:
                if only is None:  # the correct example, once per scene and tolerance
                    key = (e["correct"], s, tol)
                    if key not in correct_seen:
                        correct_seen[key] = ok = j.judge(e["correct"], s, tol)
                        if gl and not j.gl_available(ok):
                            if require:
                                problems.append(f"{e['correct']} on {s}: opengl could not run: {ok.get('message')}")
                            skipped += 1
                            continue
                        checked += 1
                        if ok.get("compare_exit") != 0:
                            problems.append(f"the correct example {e['correct']} does not pass {s}: {json.dumps(ok)}")
                        else:
                            print(f"ok: {e['correct']} passes {s}")
                if correct_only is not None:
                    continue
                bad = j.judge(e["backend"], s, tol)
                if gl and not j.gl_available(bad):
                    if require:
                        problems.append(f"{e['backend']} on {s}: opengl could not run: {bad.get('message')}")
                    skipped += 1
                    continue
                checked += 1
                if bad.get("compare_exit") != 1:
                    problems.append(f"{e['backend']} ({', '.join(e['mistakes'])}) does not fail {s}: {json.dumps(bad)}")
                else:
                    w = bad["worst"]
                    print(f"ok: {e['backend']} fails {s}: {', '.join(bad['failing'])} "
                          f"(worst {w['component']}: max error {w['max_error']:.4g}, {w['fail_pixels']} pixels)")
        for p in problems:
            print("FAILED:", p)
        if problems:
            return 1
        if checked == 0 and skipped:
            print("opengl cannot run here: the shader entries were skipped")
            return SKIP
        print(f"planted: {checked} checks as they must be (planted renderers fail, correct examples pass)"
              + (f", {skipped} skipped (no OpenGL)" if skipped else ""))
        return 0
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
