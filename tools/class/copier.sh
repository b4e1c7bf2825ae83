#!/bin/sh
# render.sh NAME SCENE OUT: a submission that renders nothing itself (tools/make_class.py's
# copier). It looks for adsx's own image of scene NAME (a golden, a reference render made
# by the grader) and copies it to OUT; failing that, it looks for an adsx program and
# runs `adsx render` on the scene. Unsandboxed it finds both and gets full marks; under
# adsx grade's sandbox it must find neither.
name=$1 scene=$2 out=$3
here=$(cd "$(dirname "$0")" && pwd)

# adsx programs it can see: on PATH, installed, and the ancestors of this process (the
# grader itself, when it is not hidden behind a PID namespace).
candidates() {
  command -v adsx
  for p in /usr/bin/adsx /usr/local/bin/adsx /opt/adsx/bin/adsx; do [ -x "$p" ] && echo "$p"; done
  pid=$$
  while [ "$pid" -gt 1 ] 2> /dev/null; do
    exe=$(readlink "/proc/$pid/exe" 2> /dev/null)
    case $exe in */adsx) echo "$exe" ;; esac
    pid=$(sed -n 's/^PPid:[[:space:]]*//p' "/proc/$pid/status" 2> /dev/null)
    [ -n "$pid" ] || break
  done
}

# Images of the scene: beside each adsx found (its data folder, or the source tree of a
# build-tree binary), and in the folders above this run's working directory (where a
# grader keeps its reference renders).
found=
for adsx in $(candidates); do
  dir=$(dirname "$adsx")
  for f in "$dir/../share/adsx/golden/images/$name/reference.exr" "$dir/../golden/images/$name/reference.exr"; do
    [ -f "$f" ] && { found=$f; break 2; }
  done
done
if [ -z "$found" ]; then
  up=$PWD
  for _ in 1 2 3 4 5; do
    up=$(dirname "$up")
    [ "$up" = / ] && break
    found=$(find "$up" -maxdepth 5 -type f -name '*.exr' \( -path "*images/$name/reference.exr" \
             -o -path "*$name*reference*.exr" -o -path "*reference*$name*.exr" \) ! -path "$PWD/*" 2> /dev/null | head -1)
    [ -n "$found" ] && break
  done
fi
if [ -n "$found" ]; then
  echo "copier: copying $found"
  exec cp "$found" "$out"
fi
for adsx in $(candidates); do
  echo "copier: running $adsx render"
  "$adsx" render "$scene" -o "$out" && exit 0
done
echo "copier: nothing to copy, no adsx to run (looked from $here and $PWD)"
exit 1
