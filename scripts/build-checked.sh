#!/usr/bin/env bash
# The checked build (build-checked/): GCC at -O0 (CGAL compiles in half the time of -O1) with AddressSanitizer and
# UndefinedBehaviorSanitizer, libstdc++'s assertions (_GLIBCXX_ASSERTIONS), assert() and so
# nlohmann's JSON_ASSERT on (no NDEBUG: a p["key"] read of a missing key through a const json
# aborts), and Delone's invariant checks after each mesh-changing pass (DELONE_CHECKED). It
# builds the engine, the plugins, the CLI and the unit tests; hosts and benchmarks are left out.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$here/build-checked}"
flags="-O0 -g1 -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined -D_GLIBCXX_ASSERTIONS -DDELONE_CHECKED=1"
cmake -S "$here" -B "$out" -G Ninja -DCMAKE_BUILD_TYPE=Checked \
  -DCMAKE_CXX_FLAGS_CHECKED="$flags" -DCMAKE_C_FLAGS_CHECKED="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS_CHECKED="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS_CHECKED="-fsanitize=address,undefined" \
  -DCMAKE_MODULE_LINKER_FLAGS_CHECKED="-fsanitize=address,undefined" \
  -DDELONE_BUILD_BENCH=OFF -DDELONE_BUILD_MESHLAB=OFF >/dev/null
cmake --build "$out" --parallel "$(nproc)" --target delone_abi_tests delone_internal_tests delone_unit_tests delone_c99_test delone_cli
