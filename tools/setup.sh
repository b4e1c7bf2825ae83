#!/usr/bin/env bash
# Installs what adsx needs on Debian 12 (idempotent: only missing packages are
# installed) and builds it into build/. Run from anywhere; needs root or sudo for apt.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake ninja-build pkg-config git python3
  libglm-dev libopenimageio-dev openimageio-tools libopenexr-dev libpng-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  clang libclang-rt-14-dev
  povray blender
  libegl-dev libgl-dev libopengl-dev libegl-mesa0 libgl1-mesa-dri
  gnuplot-nox hyperfine chromium nodejs
  bubblewrap util-linux  # the sandbox of backend files (docs/security.md), prlimit for their limits
  python3-jsonschema  # Gradescope results.json checked against its schema (tests/grade)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq "${missing[@]}"
else
  echo "setup: all packages present"
fi

# three.js for examples/webgl/three (pinned in its package-lock.json), from npm's registry
# here and never at run time. Debian's npm unless the nodejs installed brings its own.
if ! command -v npm > /dev/null; then
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq npm
fi
if [ ! -f examples/webgl/three/node_modules/three/build/three.module.js ]; then
  echo "setup: installing three.js for examples/webgl/three"
  npm ci --prefix examples/webgl/three --no-audit --no-fund > /dev/null
fi

werror=OFF
[ -n "${CI:-}" ] && werror=ON
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DADSX_WERROR="$werror" > build.log 2>&1 ||
  { cat build.log; exit 1; }
cmake --build build -j "$(nproc)" >> build.log 2>&1 || { tail -n 60 build.log; exit 1; }
echo "setup: built build/adsx"
