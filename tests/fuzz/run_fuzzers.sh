#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (into BUILD, default build/fuzz) and runs each for
# SECONDS (default 60), two at a time, on corpora seeded from real files: assimp's glTF and
# OBJ models, CGAL's meshes converted by the delone CLI into every format, the bad-input
# corpus, and each operation's schema and defaults. Every input in regressions/<target>/ is
# replayed first (what fuzzing once found stays fixed). A crash, sanitizer report, leak,
# timeout (10 s an input) or 2 GB of memory fails the run and prints the input. The seed is
# fixed (FUZZ_SEED, default 1) so a CI run is repeatable; longer campaigns vary it.
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
cli="$(realpath "$1")" meshes="$(realpath "$2")"
seconds="${3:-60}"
build="${4:-$root/build/fuzz}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
export TMPDIR="$work"

CC=clang CXX=clang++ cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=None >/dev/null || exit 1
cmake --build "$build" --parallel "$(nproc)" >"$work/build.log" 2>&1 || { tail -40 "$work/build.log"; exit 1; }

targets=(${FUZZ_TARGETS:-glb gltf obj off ply stl xyz parameters}) # FUZZ_TARGETS picks some
for t in "${targets[@]}"; do mkdir -p "$work/corpus/$t"; done
seed() { # target file
  [ -d "$work/corpus/$1" ] || return 0
  local size
  size=$(stat -c %s "$2")
  [ "$size" -le 65536 ] && cp "$2" "$work/corpus/$1/$(basename "$2")"
}
for f in $(find /usr/share/assimp/models/glTF2 -name '*.glb' -size -64k); do seed glb "$f"; done
for f in $(find /usr/share/assimp/models/glTF2 -name '*.gltf' -size -64k); do seed gltf "$f"; done
for f in $(find /usr/share/assimp/models/OBJ -name '*.obj' -size -64k); do seed obj "$f"; done
for f in "$root"/tests/data/bad/*.*; do
  ext="${f##*.}"
  [ -d "$work/corpus/$ext" ] && seed "$ext" "$f"
done
for m in tetrahedron cube octahedron icosahedron pyramid quad triangle star; do
  src="$meshes/$m.off"
  [ -f "$src" ] || continue
  seed off "$src"
  for ext in glb gltf obj ply stl xyz; do
    embed=()
    [ "$ext" = gltf ] && embed=(--embed)
    "$cli" convert "$src" "$work/$m.$ext" "${embed[@]}" >/dev/null 2>&1 && seed "$ext" "$work/$m.$ext"
  done
  "$cli" convert "$src" "$work/$m-ascii.ply" --ascii >/dev/null 2>&1 && seed ply "$work/$m-ascii.ply"
  "$cli" convert "$src" "$work/$m-ascii.stl" --ascii >/dev/null 2>&1 && seed stl "$work/$m-ascii.stl"
done
"$cli" ops --json >"$work/ops.json" || exit 1
export DELONE_FUZZ_SCHEMAS="$work/ops.json"
python3 - "$work" <<'PY'
import json, sys
work = sys.argv[1]
ops = json.load(open(f"{work}/ops.json"))
for i, op in enumerate(ops):
    props = op["schema"].get("properties", {})
    defaults = {k: p["default"] for k, p in props.items() if "default" in p}
    open(f"{work}/corpus/parameters/defaults-{i}", "wb").write(bytes([i]) + json.dumps(defaults).encode())
    open(f"{work}/corpus/parameters/schema-{i}", "wb").write(bytes([255]) + json.dumps(op["schema"]).encode())
PY
for t in "${targets[@]}"; do
  echo "fuzz_$t: $(ls "$work/corpus/$t" | wc -l) seeds"
done

status=0
run_one() {
  local t="$1" bin="$build/fuzz_$1" log="$work/$1.log"
  mkdir -p "$work/artifacts"
  if [ -d "$here/regressions/$t" ] && [ -n "$(ls "$here/regressions/$t")" ]; then
    if ! "$bin" -runs=1 -timeout=10 -rss_limit_mb=2048 "$here/regressions/$t"/* >"$log.replay" 2>&1; then
      echo "FAIL: fuzz_$t: a regression input fails again"; tail -30 "$log.replay"; return 1
    fi
  fi
  "$bin" "$work/corpus/$t" -seed="${FUZZ_SEED:-1}" -max_total_time="$seconds" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$work/artifacts/$t-" >"$log" 2>&1
  local rc=$?
  local runs
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  if [ "$rc" -ne 0 ]; then
    echo "FAIL: fuzz_$t exited $rc after ${runs:-?} runs"
    grep -m1 -A30 "ERROR\|runtime error\|Timeout\|out-of-memory\|deadly signal" "$log"
    mkdir -p "$build/findings"
    for a in "$work/artifacts/$t-"*; do
      [ -f "$a" ] || continue
      cp "$a" "$build/findings/"
      echo "input ($(stat -c %s "$a") bytes) kept as $build/findings/$(basename "$a"); base64: $(base64 -w0 "$a" | head -c 4000)"
    done
    return 1
  fi
  echo "fuzz_$t: ${runs:-?} inputs in $seconds s, no crash, leak or hang"
}
pids=()
for t in "${targets[@]}"; do
  run_one "$t" &
  pids+=($!)
  # two at a time
  if [ "${#pids[@]}" -ge 2 ]; then
    wait "${pids[0]}" || status=1
    pids=("${pids[@]:1}")
  fi
done
for p in "${pids[@]}"; do wait "$p" || status=1; done
exit $status
