#!/usr/bin/env bash
# Installs what the tests need, builds, and runs every test: ctest on all cores (unit, ABI,
# formats, CLI and batch, Slurm, bad-input corpus, glTF validator, install consumer, Blender,
# MeshLab), then the checked build (ASan + UBSan, libstdc++ and nlohmann assertions, invariant
# checks) with its tests, then the libFuzzer targets for 60 s each (the whole run stays under
# 45 minutes on 2 cores; longer campaigns: tests/fuzz/run_fuzzers.sh with more seconds).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
"$here/scripts/install-deps.sh"
# Benchmarks are not tests: leaving them out saves a third of the build (scripts/build.sh
# alone builds them).
DELONE_BUILD_BENCH=OFF "$here/scripts/build.sh"
(cd "$here/build" && ctest --output-on-failure --parallel "$(nproc)" --timeout 900)
"$here/scripts/build-checked.sh"
"$here/scripts/test-checked.sh"
bash "$here/tests/fuzz/run_fuzzers.sh" "$here/build/bin/delone" "$here/build/testdata/data/meshes" 60
