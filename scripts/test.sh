#!/usr/bin/env bash
# Installs what the tests need, builds, and runs every test (unit, ABI, formats, CLI, glTF
# validator, install consumer) with ctest on all cores.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
"$here/scripts/install-deps.sh"
"$here/scripts/build.sh"
cd "$here/build"
ctest --output-on-failure --parallel "$(nproc)" --timeout 900
