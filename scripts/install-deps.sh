#!/usr/bin/env bash
# Installs every Debian package Delone builds, tests and benchmarks with, the Khronos glTF
# validator from npm (into tests/validator/node_modules) and the exact source of the installed
# MeshLab (into .deps/, for hosts/meshlab). Idempotent.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
export DEBIAN_FRONTEND=noninteractive
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"

packages=(
  build-essential cmake ninja-build pkg-config git
  libcgal-dev libgmp-dev libmpfr-dev libeigen3-dev libtbb-dev
  libembree-dev libosd-dev libtinygltf-dev
  nlohmann-json3-dev libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev
  libnanoflann-dev abigail-tools
  libcgal-demo assimp-testmodels
  libmuparser-dev libteem-dev libopenvdb-dev libimath-dev
  python3-numpy blender
  meshlab qtbase5-dev libqt5opengl5-dev libglew-dev xvfb xauth dpkg-dev
  slurm-wlm munge clang libclang-rt-14-dev time
)
# Node.js and npm run the Khronos glTF validator; a machine that has them already keeps its own.
command -v node >/dev/null 2>&1 || packages+=(nodejs)
command -v npm >/dev/null 2>&1 || packages+=(npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The exact source of the installed MeshLab, which hosts/meshlab builds against.
"$here/scripts/fetch-meshlab-source.sh"

# The Khronos glTF validator, pinned in tests/validator/package.json.
if [ ! -d "$here/tests/validator/node_modules/gltf-validator" ]; then
  (cd "$here/tests/validator" && npm ci --no-audit --no-fund --silent)
fi
