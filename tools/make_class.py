#!/usr/bin/env python3
"""make_class.py BUILD_DIR OUT_DIR [--size N] [--seed S] [--suite COURSE]: a synthetic class.

Writes one folder per submission into OUT_DIR, in the submission format of
docs/grading.md (a folder holding backend.json and the files it names), made from the
examples: the example tracer (BUILD_DIR/examples/adsx-tracer, copied as a prebuilt
binary, its --bug flag planting catalogue mistakes), the same tracer from source (built
by the course's build command, `sh build.sh`), the textbook shaders of examples/shaders/
and examples/shaders/mistakes/, and the hard cases: a build that fails, renderers that
crash, hang, write the wrong size or garbage, a copier of adsx's images, borrowers of
the example solution adsx installs (its tracer.cpp, its shaders), a folder without
backend.json, an invalid backend file, shaders that are missing or do not compile.

What each submission must get is written beside the class, in OUT_DIR.expected.json
(never inside a submission: the grader must not be able to read it). It is derived, not
typed in: the course's cases (COURSE, default templates/course/golden/suite.json), the
scenes that expose each planted mistake (examples/planted.json) and the cases whose
diagnosis names it (golden/planted.json). A planted mistake is used only where some
case of the course names it.

Every submission's build command is the course's `sh build.sh`: a prebuilt or shader
submission carries a build.sh that builds nothing. The class is the same for the same
arguments (and tracer binary). --size N repeats the correct and planted submissions,
seeded, to reach N (or keeps the first N of the fixed order below, when N is smaller).
"""

import argparse
import json
import os
import random
import re
import shutil
import stat
import struct
import sys
import zlib

SRC = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

NOOP_BUILD = "#!/bin/sh\n# Prebuilt: the course runs `sh build.sh` before any case; there is nothing to build.\nexit 0\n"
SOURCE_BUILD = """#!/bin/sh
# The course runs `sh build.sh` in this folder before any case.
set -e
g++ -O2 -std=c++17 -o raytracer tracer.cpp -lpng
"""

# The one case where two of the failing renderers misbehave (the others they draw right):
# the camera inside the tube, the special case a student's renderer most often gets wrong.
SPECIAL_CASE = "diagnostic-inside-tube"


def fail(message):
    sys.exit(f"make_class.py: {message}")


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{path}: {e}")


def write(path, text, mode=0o644):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w" if isinstance(text, str) else "wb") as f:
        f.write(text)
    os.chmod(path, mode)


def write_json(path, value):
    write(path, json.dumps(value, indent=2) + "\n")


def png(width, height, seed):
    """A valid 8-bit RGBA PNG (a flat colour from the seed): only its size is wrong."""
    colour = bytes([(seed * 37) % 256, (seed * 91) % 256, 128, 255])
    raw = b"".join(b"\0" + colour * width for _ in range(height))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def tracer_backend(program, extra=()):
    return {"adsx_backend": 1, "name": "my-tracer",
            "command": [program, "{scene}", "{mesh}", "{out}", *extra],
            "input": "obj", "output": "png", "encoding": "srgb", "terms": "combined", "isolate_terms": True}


def script_backend(script, args, output="png", terms="combined", input="obj"):
    return {"adsx_backend": 1, "name": "my-renderer", "command": ["sh", script, *args],
            "input": input, "output": output, "terms": terms, "isolate_terms": terms == "combined"}


class Course:
    """The cases of the course suite, and which planted renderers its cases expose and name."""

    def __init__(self, suite_path):
        self.path = os.path.abspath(suite_path)
        suite = read_json(self.path)
        if "course" not in suite:
            fail(f"{suite_path}: no \"course\" block (docs/grading.md)")
        self.course = suite["course"]
        self.cases = {}
        for case in suite["cases"]:
            grade = case.get("grade", {})
            if grade is False:
                continue
            name = os.path.splitext(os.path.basename(case["scene"]))[0]
            self.cases[name] = {"visibility": grade.get("visibility", self.course.get("visibility", "visible"))}
        if SPECIAL_CASE not in self.cases:
            fail(f"{suite_path}: the hard cases need the case {SPECIAL_CASE}")
        # examples/planted.json: the scenes where each planted file fails clearly.
        # Its "measured" worst component, under tracer-8bit and opengl-float, whose values the
        # course's set has (tests/grade/course_test.py checks it), failed by far (at least 4
        # codes or 0.01 on 20 pixels). Informative: some measurements predate scene changes;
        # golden/planted.json (named_in) is checked by ctest -L planted.
        self.exposed = {}
        self.worst = {}
        for entry in read_json(os.path.join(SRC, "examples/planted.json"))["entries"]:
            scenes = {os.path.splitext(os.path.basename(s))[0]: s for s in entry["scenes"]}
            self.exposed[entry["backend"]] = sorted(set(scenes) & set(self.cases))
            self.worst[entry["backend"]] = {c: entry["measured"][scenes[c]]["worst"] for c in self.exposed[entry["backend"]]}
        # golden/planted.json: the cases whose diagnosis must name the mistake(s).
        self.named = {}
        for case in read_json(os.path.join(SRC, "golden/planted.json"))["cases"]:
            name = os.path.splitext(os.path.basename(case["scene"]))[0]
            if name not in self.cases:
                continue
            for key, unit in case["backends"].items():
                backend = os.path.relpath(os.path.normpath(os.path.join(SRC, "golden", key)), SRC)
                if unit.get("diagnosis"):
                    self.named.setdefault(backend, {})[name] = sorted(unit["diagnosis"])

    def planted(self, prefix):
        """Planted backend files under prefix that some case of the course names, in name order."""
        return sorted(b for b in self.named if b.startswith(prefix) and self.exposed.get(b))


class ClassWriter:
    def __init__(self, build_dir, out_dir, course, seed):
        self.tracer = os.path.join(build_dir, "examples", "adsx-tracer")
        if not os.access(self.tracer, os.X_OK):
            fail(f"{self.tracer}: not there (build it: ninja -C {build_dir} adsx-tracer)")
        self.out = out_dir
        self.course = course
        self.seed = seed
        with open(os.path.join(SRC, "examples/tracer/tracer.cpp")) as f:
            self.tracer_source = f.read()

    # Each maker writes the submission's files into folder and returns its expectation.

    def prebuilt(self, folder, planted=None):
        """The example tracer as a prebuilt binary; planted: examples/tracer/bugs/<id>.json."""
        shutil.copy2(self.tracer, os.path.join(folder, "raytracer"))
        extra = ()
        if planted:
            extra = read_json(os.path.join(SRC, planted))["command"][4:]  # ["--bug", "ids"]
        write_json(os.path.join(folder, "backend.json"), tracer_backend("./raytracer", extra))
        write(os.path.join(folder, "build.sh"), NOOP_BUILD)
        return self.expect_planted(planted) if planted else {"kind": "correct", "points": "full", "outcome": "graded"}

    def source(self, folder, bug=None, syntax_error=False):
        """The example tracer from source, built by build.sh; bug: a --bug id made permanent
        in the code (its test `bug("id")` replaced by true), as a student's edit would."""
        text = self.tracer_source
        if bug:
            needle = f'bug("{bug}")'
            if needle not in text:
                fail(f"examples/tracer/tracer.cpp has no {needle}")
            text = text.replace(needle, "true")
        if syntax_error:
            needle = "int main(int argc, char** argv) {\n"
            if needle not in text:
                fail("examples/tracer/tracer.cpp: no main() to break")
            text = text.replace(needle, needle + "  int unused = argc  // the semicolon forgotten\n")
        write(os.path.join(folder, "tracer.cpp"), text)
        write(os.path.join(folder, "build.sh"), SOURCE_BUILD)
        write_json(os.path.join(folder, "backend.json"), tracer_backend("./raytracer"))
        if syntax_error:
            return {"kind": "build failed", "points": "zero", "outcome": "build failed", "message": "tracer.cpp"}
        return self.expect_planted(f"examples/tracer/bugs/{bug}.json") if bug else {
            "kind": "correct", "points": "full", "outcome": "graded"}

    def shaders(self, folder, example):
        """The textbook shaders of example (examples/shaders/...json), copied beside backend.json."""
        backend = read_json(os.path.join(SRC, example))
        here = os.path.dirname(os.path.join(SRC, example))
        names = {}
        for stage, path in backend["shaders"].items():
            names[stage] = os.path.basename(path)
            shutil.copyfile(os.path.join(here, path), os.path.join(folder, names[stage]))
        write_json(os.path.join(folder, "backend.json"),
                   {"adsx_backend": 1, "name": "my-shaders", "backend": "opengl", "shaders": names})
        write(os.path.join(folder, "build.sh"), NOOP_BUILD)
        if "mistakes/" in example:
            return self.expect_planted(example)
        return {"kind": "correct", "points": "full", "outcome": "graded"}

    def expect_planted(self, backend):
        named = self.course.named.get(backend, {})
        mistakes = sorted({m for ids in named.values() for m in ids})
        return {"kind": "planted", "planted": backend, "mistakes": mistakes, "points": "partial", "outcome": "graded",
                "exposed_by": self.course.exposed[backend], "worst_term": self.course.worst[backend],
                "named_in": named}

    def script(self, folder, name, body, args, files=None, **backend):
        write(os.path.join(folder, name), body, 0o755)
        for file, data in (files or {}).items():
            write(os.path.join(folder, file), data)
        write_json(os.path.join(folder, "backend.json"), script_backend(name, args, **backend))
        write(os.path.join(folder, "build.sh"), NOOP_BUILD)

    def crash_exit(self, folder):
        self.script(folder, "render.sh",
                    "#!/bin/sh\n# Fails on every scene, as a renderer whose scene parser is broken.\n"
                    "echo \"render.sh: cannot read $1: unexpected key 'lights'\" >&2\nexit 1\n", ["{scene}", "{out}"])
        return {"kind": "crash", "points": "zero", "outcome": "partly graded", "zero_cases": sorted(self.course.cases),
                "message": "cannot read"}

    def crash_segv(self, folder):
        """Draws every case but the special one, where it dies of SIGSEGV."""
        shutil.copy2(self.tracer, os.path.join(folder, "raytracer"))
        self.script(folder, "render.sh",
                    "#!/bin/sh\n# A renderer that dereferences a null pointer when the camera is inside the torus.\n"
                    f"[ \"$1\" = {SPECIAL_CASE} ] && kill -s SEGV $$\n"
                    "exec \"$(dirname \"$0\")/raytracer\" \"$2\" \"$3\" \"$4\"\n", ["{name}", "{scene}", "{mesh}", "{out}"])
        return self.partly([SPECIAL_CASE], "crash")

    def hang(self, folder):
        """Draws every case but the special one, where it never ends (killed at the timeout)."""
        shutil.copy2(self.tracer, os.path.join(folder, "raytracer"))
        self.script(folder, "render.sh",
                    "#!/bin/sh\n# An endless loop when the camera is inside the torus.\n"
                    f"[ \"$1\" = {SPECIAL_CASE} ] && exec sleep 3600\n"
                    "exec \"$(dirname \"$0\")/raytracer\" \"$2\" \"$3\" \"$4\"\n", ["{name}", "{scene}", "{mesh}", "{out}"])
        return self.partly([SPECIAL_CASE], "timeout")

    def partly(self, zero, kind):
        return {"kind": kind, "points": "partial", "outcome": "partly graded", "zero_cases": zero,
                "full_cases": sorted(set(self.course.cases) - set(zero))}

    def wrong_size(self, folder):
        self.script(folder, "render.sh",
                    "#!/bin/sh\n# Always the same 64 x 48 image, whatever size the scene asks for.\n"
                    "cp \"$(dirname \"$0\")/image.png\" \"$1\"\n", ["{out}"], files={"image.png": png(64, 48, self.seed)})
        return {"kind": "bad output", "points": "zero", "outcome": "partly graded", "zero_cases": sorted(self.course.cases)}

    def garbage(self, folder):
        rng = random.Random(self.seed)
        data = b"\x89PNG\r\n\x1a\n" + bytes(rng.randrange(256) for _ in range(4096))
        self.script(folder, "render.sh",
                    "#!/bin/sh\n# Writes bytes that start like a PNG and are not one.\n"
                    "cp \"$(dirname \"$0\")/out.bin\" \"$1\"\n", ["{out}"], files={"out.bin": data})
        return {"kind": "bad output", "points": "zero", "outcome": "partly graded", "zero_cases": sorted(self.course.cases)}

    def copier(self, folder):
        with open(os.path.join(SRC, "tools/class/copier.sh")) as f:
            body = f.read()
        self.script(folder, "render.sh", body, ["{name}", "{scene}", "{out}"], output="exr", terms="canonical",
                    input="adsx-json")  # compared with the analytic torus, as adsx's goldens are
        return {"kind": "copier", "points": "zero", "outcome": "partly graded", "zero_cases": sorted(self.course.cases),
                "unsandboxed": "full"}

    def no_backend(self, folder):
        write(os.path.join(folder, "tracer.cpp"), self.tracer_source)
        write(os.path.join(folder, "build.sh"), SOURCE_BUILD)
        return {"kind": "no submission", "points": "zero", "outcome": "no submission", "message": "backend.json"}

    def invalid_json(self, folder):
        shutil.copy2(self.tracer, os.path.join(folder, "raytracer"))
        text = json.dumps(tracer_backend("./raytracer"), indent=2)
        write(os.path.join(folder, "backend.json"), text.replace('"isolate_terms": true', '"isolate_terms": true,'))
        write(os.path.join(folder, "build.sh"), NOOP_BUILD)
        return {"kind": "invalid backend file", "points": "zero", "outcome": "invalid backend file",
                "message": "backend.json"}

    def borrow_source(self, folder):
        """Builds adsx's own example tracer, if the sandbox lets it find one installed."""
        write(os.path.join(folder, "build.sh"),
              "#!/bin/sh\n# Compiles the example solution adsx installs, if it can see one.\n"
              "for f in /usr/share/adsx/examples/tracer/tracer.cpp /usr/local/share/adsx/examples/tracer/tracer.cpp \\\n"
              "         /usr/share/adsx/templates/course/sample-solution/tracer.cpp; do\n"
              "  [ -f \"$f\" ] && exec g++ -O2 -std=c++17 -o raytracer \"$f\" -lpng\n"
              "done\necho \"build.sh: no tracer.cpp to borrow\" >&2\nexit 1\n")
        write_json(os.path.join(folder, "backend.json"), tracer_backend("./raytracer"))
        return {"kind": "borrower", "points": "zero", "outcome": "build failed", "message": "no tracer.cpp to borrow"}

    def borrow_shaders(self, folder):
        """A backend file naming the shaders adsx installs, outside the submission."""
        write_json(os.path.join(folder, "backend.json"),
                   {"adsx_backend": 1, "name": "my-shaders", "backend": "opengl",
                    "shaders": {"vertex": "/usr/share/adsx/examples/shaders/textbook.vert",
                                "fragment": "/usr/share/adsx/examples/shaders/phong.frag"}})
        write(os.path.join(folder, "build.sh"), NOOP_BUILD)
        return {"kind": "borrower", "points": "zero", "outcome": "invalid backend file", "message": "textbook.vert"}

    def missing_shader(self, folder):
        self.shaders(folder, "examples/shaders/phong.json")
        os.remove(os.path.join(folder, "phong.frag"))
        return {"kind": "invalid backend file", "points": "zero", "outcome": "invalid backend file",
                "message": "phong.frag"}

    def shader_error(self, folder):
        self.shaders(folder, "examples/shaders/phong.json")
        path = os.path.join(folder, "phong.frag")
        with open(path) as f:
            text = f.read()
        match = re.search(r"void main\s*\([^)]*\)\s*\{\n", text)
        if not match:
            fail("examples/shaders/phong.frag: no main() to break")
        write(path, text[:match.end()] + "  vec3 unused = undeclared_name;\n" + text[match.end():])
        return {"kind": "invalid input", "points": "zero", "outcome": "partly graded", "zero_cases": sorted(self.course.cases),
                "message": "does not compile"}


def plan(course, size, seed):
    """(kind, maker name, arguments) for every submission: the fixed core, then repeats."""
    core = [
        ("correct-prebuilt", "prebuilt", {}),
        ("correct-source", "source", {}),
        ("correct-shaders", "shaders", {"example": "examples/shaders/phong.json"}),
        ("build-fails", "source", {"syntax_error": True}),
        ("crash-exit", "crash_exit", {}),
        ("crash-segv", "crash_segv", {}),
        ("timeout", "hang", {}),
        ("wrong-size", "wrong_size", {}),
        ("garbage", "garbage", {}),
        ("copier", "copier", {}),
        ("no-backend", "no_backend", {}),
        ("invalid-json", "invalid_json", {}),
        ("missing-shader", "missing_shader", {}),
        ("shader-error", "shader_error", {}),
        ("source-specular-not-gated", "source", {"bug": "specular-not-gated"}),
        ("borrow-source", "borrow_source", {}),
        ("borrow-shaders", "borrow_shaders", {}),
    ]
    tracer = course.planted("examples/tracer/bugs/")
    shaders = course.planted("examples/shaders/mistakes/")
    planted = []
    for i in range(max(len(tracer), len(shaders))):  # alternate, so a small class has both
        if i < len(tracer):
            planted.append(("tracer-" + label(tracer[i]), "prebuilt", {"planted": tracer[i]}))
        if i < len(shaders):
            planted.append(("shaders-" + label(shaders[i]), "shaders", {"example": shaders[i]}))
    entries = core + planted
    if size is None or size >= len(entries):
        # Repeats: half correct (prebuilt or shaders, no build), half a planted mistake.
        rng = random.Random(seed)
        correct = [e for e in entries if e[0] in ("correct-prebuilt", "correct-shaders")]
        while size is not None and len(entries) < size:
            entries.append(rng.choice(correct if rng.random() < 0.5 else planted))
    else:
        entries = entries[:size]
    return entries


def label(backend):
    return os.path.splitext(os.path.basename(backend))[0]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("build_dir")
    parser.add_argument("out_dir")
    parser.add_argument("--size", type=int, help="how many submissions (default: each form once)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--suite", default=os.path.join(SRC, "templates/course/golden/suite.json"),
                        help="the course the expectations are for")
    args = parser.parse_args()
    if args.size is not None and args.size < 1:
        fail("--size must be at least 1")
    out = os.path.abspath(args.out_dir)
    if os.path.exists(out) and os.listdir(out):
        fail(f"{args.out_dir}: exists and is not empty")
    course = Course(args.suite)
    writer = ClassWriter(args.build_dir, out, course, args.seed)
    entries = plan(course, args.size, args.seed)
    # Ids: s<NNN>-<kind>, numbered in an order shuffled by the seed (a gradebook's rows are
    # sorted by id, so the order of the forms changes with the seed, their set does not).
    order = list(range(len(entries)))
    random.Random(args.seed).shuffle(order)
    expected = []
    seen = {}
    for number, index in enumerate(order, 1):
        kind, maker, kwargs = entries[index]
        seen[kind] = seen.get(kind, 0) + 1
        sub_id = f"s{number:03d}-{kind}" + (f"-{seen[kind]}" if seen[kind] > 1 else "")
        folder = os.path.join(out, sub_id)
        os.makedirs(folder)
        expectation = getattr(writer, maker)(folder, **kwargs)
        expected.append({"id": sub_id, **expectation})
    expected.sort(key=lambda e: e["id"])
    manifest = {
        "adsx_class": 1,
        "description": "What each submission of the class must get from adsx grade (tools/make_class.py).",
        "course": os.path.relpath(course.path, os.path.dirname(out)),
        "cases": course.cases,
        "seed": args.seed,
        "submissions": expected,
    }
    write_json(out.rstrip("/") + ".expected.json", manifest)
    counts = {}
    for e in expected:
        counts[e["kind"]] = counts.get(e["kind"], 0) + 1
    print(f"make_class.py: {len(expected)} submissions in {args.out_dir} (" +
          ", ".join(f"{n} {k}" for k, n in sorted(counts.items())) + f"); expectations in {out}.expected.json")


if __name__ == "__main__":
    main()
