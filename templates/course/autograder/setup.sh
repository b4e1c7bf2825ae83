#!/usr/bin/env bash
# Gradescope runs this once, as root, when it builds the autograder's image (Ubuntu), in
# /autograder/source: the zip that make-zip.sh made (this file, run_autograder, the
# course's golden/, adsx's Debian package).
set -euo pipefail
cd "$(dirname "$0")"
export DEBIAN_FRONTEND=noninteractive
debs=(./adsx_*.deb)
[ -f "${debs[0]}" ] || { echo "setup.sh: no adsx_*.deb beside setup.sh (make-zip.sh puts it there)" >&2; exit 1; }
apt-get update -qq
# adsx (its libraries come with it as the package's dependencies); bubblewrap, the sandbox
# every submission runs in; what a submission's build.sh compiles the example tracer
# with (g++, libpng, GLM, nlohmann's JSON); Mesa's EGL and llvmpipe, which draw a
# shader submission without a GPU.
apt-get install -y -qq --no-install-recommends "${debs[0]}" bubblewrap g++ make libpng-dev libglm-dev \
  nlohmann-json3-dev libegl1 libegl-mesa0 libgl1-mesa-dri
adsx version
# Graded unsandboxed, a submission could read the reference renders: stop here, when the
# image is built, if this container cannot make bubblewrap's namespaces.
if ! bwrap --unshare-all --die-with-parent --ro-bind / / true; then
  echo "setup.sh: bubblewrap cannot make a sandbox in this container; adsx grade will refuse to grade" >&2
  exit 1
fi
chmod +x run_autograder
