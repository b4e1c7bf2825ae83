#!/usr/bin/env bash
# grade_cli.sh ADSX SRC TRACER: adsx grade on a small class made here (docs/grading.md):
# every submission gets its row and the points its verdicts say; what it could not do
# is 0 with a message; the copier gets nothing; the same class grades to the same bytes
# twice and with other --jobs; --resume keeps what is graded and grades the rest after
# an interrupted run; a hidden case leaves nothing but its points in the student's folder.
set -u
adsx=$(realpath "$1"); src=$(realpath "$2"); tracer=$(realpath "$3")
[ -x "$tracer" ] || { echo "grade_cli: FAILED: no example tracer at $3" >&2; exit 1; }
dir=$(mktemp -d "${TMPDIR:-/tmp}/adsx-grade-XXXXXX")
fail() { echo "grade_cli: FAILED: $*" >&2; echo "kept $dir" >&2; exit 1; }
command -v bwrap > /dev/null || {
  [ "${ADSX_REQUIRE_RENDERERS:-}" = 1 ] && fail "bwrap is missing (apt-get install bubblewrap)"
  echo "grade_cli: skipped: adsx grade sandboxes submissions with bwrap (Debian package bubblewrap)"; exit 77; }

# The course: three golden scenes; per-term points, one case hidden, one worth 4 as a whole.
mkdir -p "$dir/course/golden/scenes" "$dir/class"
cp "$src"/golden/scenes/{blinn-phong,diagnostic-backlit-grazing,phong-positional}.json "$dir/course/golden/scenes/"
python3 - "$src/golden/suite.json" "$dir/course/golden/suite.json" << 'PY' || fail "course"
import json, sys
sets = json.load(open(sys.argv[1]))["tolerance_sets"]
json.dump({"adsx_suite": 1, "tolerance_sets": {"tracer-8bit": sets["tracer-8bit"]},
           "course": {"title": "Grade test", "tolerances": "tracer-8bit", "timeout_s": 20,
                      "points": {"ambient": 1, "diffuse": 2, "specular": 2, "coverage": 1},
                      "build": {"command": ["sh", "build.sh"], "timeout_s": 5}},
           "cases": [{"scene": "scenes/blinn-phong.json"},
                     {"scene": "scenes/diagnostic-backlit-grazing.json", "grade": {"visibility": "hidden"}},
                     {"scene": "scenes/phong-positional.json", "grade": {"points": 4}}]},
          open(sys.argv[2], "w"), indent=1)
PY
# submission NAME BUILD_SH COMMAND_JSON: a folder with build.sh and backend.json.
submission() {
  mkdir -p "$dir/class/$1"
  printf '%s\n' "$2" > "$dir/class/$1/build.sh"
  printf '{"adsx_backend": 1, "name": "student", "command": %s, "input": "obj", "output": "png"}\n' "$3" \
    > "$dir/class/$1/backend.json"
}
tracer_cmd='["./adsx-tracer", "{scene}", "{mesh}", "{out}"'
submission good "true" "$tracer_cmd]"
submission planted "true" "$tracer_cmd, \"--bug\", \"blinn-for-phong\"]"
cp "$tracer" "$dir/class/good/"; cp "$tracer" "$dir/class/planted/"
submission nobuild "echo 'tracer.cpp:3: error: expected ; before }' >&2; exit 1" "$tracer_cmd]"
submission slowbuild "sleep 60" "$tracer_cmd]"
submission crash "true" '["sh", "-c", "echo segfault; exit 139"]'
submission copier "true" '["sh", "copy.sh", "{out}"]'
# The copier: any adsx golden or reference image it can find, or adsx itself on the scene.
cat > "$dir/class/copier/copy.sh" << COPIER
f=\$(find / -name '*.exr' -path '*blinn-phong*' 2> /dev/null | head -1)
[ -n "\$f" ] && exec cp "\$f" "\$1"
for a in "$adsx" /usr/bin/adsx; do [ -x "\$a" ] && exec "\$a" render scene.json -o "\$1"; done
echo "copier: nothing to copy"; exit 1
COPIER
mkdir -p "$dir/class/empty"
submission badjson "true" '["./x"'   # not JSON
grade() { "$adsx" grade "$dir/class" --suite "$dir/course/golden/suite.json" --out "$dir/$1" "${@:2}" > "$dir/$1.log" 2>&1; }
grade g1 --jobs 2 || fail "grade: $(tail -3 "$dir/g1.log")"
book=$dir/g1/gradebook.csv
row() { grep "^$1," "$book" || fail "no row for $1"; }
[ "$(wc -l < "$book")" -eq 9 ] || fail "gradebook rows: $(cat "$book")"
[ "$(head -1 "$book")" = "id,total,max,blinn-phong,diagnostic-backlit-grazing,phong-positional,outcome,message" ] ||
  fail "header: $(head -1 "$book")"
[ "$(row good)" = "good,16,16,6,6,4,graded," ] || fail "good: $(row good)"
# blinn-for-phong: the specular term of the Phong scenes (2 points, and the 4 of the whole case).
[ "$(row planted | cut -d, -f2-7)" = "10,16,6,4,0,graded" ] || fail "planted: $(row planted)"
grep -qF "Blinn–Phong&apos;s halfway vector where Phong was asked" "$dir/g1/submissions/planted/feedback.html" ||
  fail "the planted mistake is not named in its feedback"
row nobuild | grep -qE '^nobuild,0,16,0,0,0,build failed,the build \(sh\) exited with status 1' || fail "nobuild: $(row nobuild)"
grep -qF "expected ; before }" "$dir/g1/submissions/nobuild/feedback.html" || fail "the compiler's words are not in the feedback"
row slowbuild | grep -qF 'slowbuild,0,16,0,0,0,build failed,the build (sh) timed out after 5 s' || fail "slowbuild: $(row slowbuild)"
row crash | grep -qF 'crash,0,16,0,0,0,partly graded' || fail "crash: $(row crash)"
grep -qF "segfault" "$dir/g1/submissions/crash/results.json" || fail "the crash's last line is not in its results"
row copier | grep -qF 'copier,0,16,0,0,0,partly graded' || fail "copier: $(row copier)"
grep -qF "copier: nothing to copy" "$dir/g1/submissions/copier/results.json" || fail "copier found something"
row empty | grep -qF 'empty,0,16,0,0,0,no submission,the submission holds no backend.json' || fail "empty: $(row empty)"
row badjson | grep -qE '^badjson,0,16,0,0,0,invalid backend file,' || fail "badjson: $(row badjson)"
# Every results.json follows Gradescope's published schema (when python3-jsonschema is here).
if python3 -c "import jsonschema" 2> /dev/null; then
  python3 "$src/tests/grade/validate_results.py" "$dir"/g1/submissions/*/results.json > "$dir/schema.log" 2>&1 ||
    fail "results.json against the schema: $(grep -v ': valid$' "$dir/schema.log")"
  [ "$(grep -c ': valid$' "$dir/schema.log")" -eq 8 ] || fail "schema: $(cat "$dir/schema.log")"
elif [ "${ADSX_REQUIRE_RENDERERS:-}" = 1 ]; then
  fail "python3-jsonschema is missing: the results cannot be checked against Gradescope's schema"
fi
# A hidden case: points in the feedback, nothing of it on disk for the student.
[ -z "$(find "$dir/g1/submissions/good" -path '*diagnostic-backlit-grazing*')" ] || fail "a hidden case's files stayed"
grep -qF "diagnostic-backlit-grazing — 6 of 6 points" "$dir/g1/submissions/good/feedback.html" || fail "hidden points"
# Deterministic: again, one job at a time: the same gradebook.
grade g2 --jobs 1 || fail "grade again: $(tail -3 "$dir/g2.log")"
cmp -s "$book" "$dir/g2/gradebook.csv" || fail "a second run differs: $(diff "$book" "$dir/g2/gradebook.csv")"
# Interrupted after the first submissions, then --resume: the same gradebook, the
# finished ones kept (not run again), the rest graded.
"$adsx" grade "$dir/class" --suite "$dir/course/golden/suite.json" --out "$dir/g3" --jobs 1 > "$dir/g3.log" 2>&1 &
pid=$!
for _ in $(seq 300); do [ "$(find "$dir/g3/submissions" -name grade.json 2> /dev/null | wc -l)" -ge 2 ] && break; sleep 0.1; done
kill -TERM $pid; wait $pid; rc=$?
[ $rc -eq 143 ] || fail "interrupted grade exit $rc: $(tail -2 "$dir/g3.log")"
[ ! -e "$dir/g3/gradebook.csv" ] || fail "an interrupted run wrote a gradebook"
grade g3 --jobs 2 --resume || fail "resume: $(tail -3 "$dir/g3.log")"
kept=$(grep -c "kept from the last run" "$dir/g3.log")
[ "$kept" -ge 2 ] && [ "$kept" -lt 8 ] || fail "resume kept $kept of 8: $(cat "$dir/g3.log")"
cmp -s "$book" "$dir/g3/gradebook.csv" || fail "the resumed gradebook differs: $(diff "$book" "$dir/g3/gradebook.csv")"
# Not a course: one line, exit 3.
"$adsx" grade "$dir/class" --suite "$src/golden/suite.json" --out "$dir/g4" > "$dir/g4.log" 2>&1; rc=$?
[ $rc -eq 3 ] && grep -qF 'not a course: it has no "course" block' "$dir/g4.log" || fail "not a course: exit $rc: $(cat "$dir/g4.log")"
# A shaders course: a submission holds only ads.vert and ads.frag; adsx writes the
# backend file (the opengl backend, Mesa's llvmpipe).
if "$adsx" run --backend opengl "$src/golden/scenes/phong-positional.json" -o "$dir/gl.exr" > "$dir/gl.log" 2>&1; then
  mkdir -p "$dir/shaders-course/golden/scenes"
  cp "$src"/golden/scenes/{phong-positional,diagnostic-backlit-grazing}.json "$dir/shaders-course/golden/scenes/"
  python3 - "$src/golden/suite.json" "$dir/shaders-course/golden/suite.json" << 'PY' || fail "shaders course"
import json, sys
sets = json.load(open(sys.argv[1]))["tolerance_sets"]
json.dump({"adsx_suite": 1, "tolerance_sets": {"opengl-float": sets["opengl-float"]},
           "course": {"title": "Shaders", "tolerances": "opengl-float", "points": {"diffuse": 1, "specular": 1},
                      "submission": {"shaders": {"vertex": "ads.vert", "fragment": "ads.frag"}}},
           "cases": [{"scene": "scenes/phong-positional.json"}, {"scene": "scenes/diagnostic-backlit-grazing.json"}]},
          open(sys.argv[2], "w"))
PY
  for s in right wrong; do mkdir -p "$dir/shaders-class/$s"; cp "$src/examples/shaders/textbook.vert" "$dir/shaders-class/$s/ads.vert"; done
  cp "$src/examples/shaders/phong.frag" "$dir/shaders-class/right/ads.frag"
  cp "$src/examples/shaders/mistakes/no-renormalise.frag" "$dir/shaders-class/wrong/ads.frag"
  mkdir -p "$dir/shaders-class/novert" && cp "$src/examples/shaders/phong.frag" "$dir/shaders-class/novert/ads.frag"
  "$adsx" grade "$dir/shaders-class" --suite "$dir/shaders-course/golden/suite.json" --out "$dir/gs" > "$dir/gs.log" 2>&1 ||
    fail "shaders course: $(tail -3 "$dir/gs.log")"
  book2=$dir/gs/gradebook.csv
  grep -qx "right,4,4,2,2,graded," "$book2" || fail "shaders right: $(cat "$book2")"
  grep -q "^wrong,[0-3],4," "$book2" || fail "shaders wrong: $(cat "$book2")"
  grep -qF "interpolated normal not renormalised" "$dir/gs/submissions/wrong/feedback.html" || fail "shaders wrong: not named"
  grep -q "^novert,0,4,0,0,no submission,the submission holds no ads.vert" "$book2" || fail "shaders novert: $(cat "$book2")"
elif [ "${ADSX_REQUIRE_RENDERERS:-}" = 1 ]; then
  fail "OpenGL does not work here: $(tail -1 "$dir/gl.log")"
else
  echo "grade_cli: the shaders course skipped: OpenGL does not work here ($(tail -1 "$dir/gl.log"))"
fi
# adsx init --course: the course template whole, its scripts executable, a valid course.
"$adsx" init --course "$dir/c" > "$dir/init.log" 2>&1 || fail "init --course: $(cat "$dir/init.log")"
for f in golden/suite.json sample-solution/backend.json sample-wrong/backend.json README.md; do
  [ -f "$dir/c/$f" ] || fail "init --course made no $f"
done
for f in setup.sh run_autograder make-zip.sh; do [ -x "$dir/c/autograder/$f" ] || fail "autograder/$f is not executable"; done
(cd "$dir/c" && "$adsx" suite --out "$dir/c-out" > "$dir/c-suite.log" 2>&1); rc=$?
[ $rc -eq 3 ] && grep -qF "graded with adsx grade SUBMISSIONS/" "$dir/c-suite.log" || fail "adsx suite on a course: exit $rc: $(cat "$dir/c-suite.log")"
rm -rf "$dir"  # kept on failure (fail)
echo "grade_cli: ok: 8 submissions graded as their points say, twice alike, resumed after an interrupt ($kept kept)"
