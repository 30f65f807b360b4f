#!/usr/bin/env bash
# Configures and builds Delone (Release) into build/ with every core; installs to build/install.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
generator=()
command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)
# DELONE_BUILD_BENCH=OFF leaves the benchmarks out (scripts/test.sh does).
cmake -S "$here" -B "$here/build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
  -DDELONE_BUILD_BENCH="${DELONE_BUILD_BENCH:-ON}" >/dev/null
cmake --build "$here/build" --parallel "$(nproc)"
