#!/bin/sh
# make-zip.sh DEB [ZIP]: Gradescope's autograder zip for this course (default
# autograder.zip beside this script). It holds, at its root, setup.sh and run_autograder
# (Gradescope requires both there), the course's golden/ (suite.json and the scenes it
# names, where adsx grade --gradescope looks: /autograder/source/golden/suite.json; never
# sample-solution/ or sample-wrong/), and DEB, adsx's Debian
# package (`cpack -G DEB` in adsx's build folder), which setup.sh installs. Build DEB on
# the Ubuntu release of the Gradescope image, so that its dependencies resolve there.
# The files carry a fixed date, so the same inputs make the same zip.
set -eu
[ $# -ge 1 ] && [ $# -le 2 ] || { echo "usage: make-zip.sh DEB [ZIP]" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
course=$(dirname "$here")
deb=$1
zip_out=${2:-$here/autograder.zip}
case $(basename "$deb") in adsx_*.deb) ;; *) echo "make-zip.sh: $deb: not adsx's package (adsx_*.deb)" >&2; exit 2 ;; esac
[ -f "$deb" ] || { echo "make-zip.sh: $deb: no such file" >&2; exit 2; }
[ -f "$course/golden/suite.json" ] || { echo "make-zip.sh: $course/golden/suite.json: no such file" >&2; exit 2; }
case $zip_out in /*) ;; *) zip_out=$PWD/$zip_out ;; esac

stage=$(mktemp -d)
trap 'rm -rf "$stage"' EXIT
cp "$here/setup.sh" "$here/run_autograder" "$deb" "$stage/"
chmod 755 "$stage/setup.sh" "$stage/run_autograder"
cp -R "$course/golden" "$stage/"
rm -rf "$stage/golden/images"  # adsx grade renders its references; goldens would only be something to copy
find "$stage" -exec touch -h -d 2000-01-01T00:00:00Z {} +
rm -f "$zip_out"
if command -v zip > /dev/null; then
  (cd "$stage" && find . -type f | sed 's|^\./||' | LC_ALL=C sort | zip -q -X "$zip_out" -@)
else
  (cd "$stage" && python3 -c 'import sys, zipfile, os
with zipfile.ZipFile(sys.argv[1], "w", zipfile.ZIP_DEFLATED) as z:
    for root, _, files in sorted(os.walk(".")):
        for f in sorted(files):
            p = os.path.join(root, f)[2:]
            i = zipfile.ZipInfo(p, (2000, 1, 1, 0, 0, 0)); i.external_attr = (os.stat(p).st_mode & 0o777) << 16
            i.compress_type = zipfile.ZIP_DEFLATED; z.writestr(i, open(p, "rb").read())' "$zip_out")
fi
echo "make-zip.sh: $zip_out: setup.sh, run_autograder, golden ($(find "$stage/golden" -name '*.json' | wc -l) files), $(basename "$deb")"
