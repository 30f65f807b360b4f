#!/usr/bin/env bash
# Throughput of `delone batch --jobs 2` on 200 small meshes (CGAL's smallest, copied under
# distinct names) against a shell loop of single `delone run`s, and against the same runs in
# parallel with `xargs -P 2`: the price of the batch's child processes, limits and summary.
# Usage: bash bench/batch_bench.sh [BUILD_DIR] [OP] [SETS...]   (default remesh.enet vertices=500)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
op="${2:-remesh.enet}"
shift 2 2>/dev/null || true
sets=("$@")
[ "${#sets[@]}" -gt 0 ] || sets=(vertices=500)
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cli="$build/bin/delone"
mkdir -p "$tmp/in"
files=($(ls -S -r "$build/testdata/data/meshes"/*.off | head -50))
for i in $(seq 0 199); do cp "${files[$((i % 50))]}" "$tmp/in/m$(printf %03d "$i").off"; done
set_args=()
for s in "${sets[@]}"; do set_args+=(--set "$s"); done

t0=$(date +%s.%N)
for f in "$tmp"/in/*.off; do
  "$cli" run "$op" -i "$f" -o "$tmp/loop-$(basename "$f" .off).glb" "${set_args[@]}" --progress none \
    --report "$tmp/loop-$(basename "$f" .off).json" >/dev/null 2>&1 || true
done
t1=$(date +%s.%N)
ls "$tmp"/in/*.off | xargs -P 2 -I{} sh -c '"$0" run "$1" -i "{}" -o "$2/xargs-$(basename "{}" .off).glb" $3 --progress none --report "$2/xargs-$(basename "{}" .off).json" >/dev/null 2>&1 || true' \
  "$cli" "$op" "$tmp" "$(printf -- '--set %s ' "${sets[@]}")"
t2=$(date +%s.%N)
"$cli" batch "$tmp/in" --op "$op" "${set_args[@]}" -o "$tmp/batch/" -j 2 --progress none --summary "$tmp/summary.jsonl" >/dev/null 2>&1 || true
t3=$(date +%s.%N)
ok=$(grep -c '"status":"ok"' "$tmp/summary.jsonl")
python3 - "$t0" "$t1" "$t2" "$t3" "$ok" "$op" "${sets[*]}" <<'PY'
import sys
t0, t1, t2, t3 = map(float, sys.argv[1:5])
ok, op, sets = sys.argv[5], sys.argv[6], sys.argv[7]
loop, xargs, batch = t1 - t0, t2 - t1, t3 - t2
print(f"200 meshes, {op} {sets}: batch -j 2 {ok} ok")
print(f"  shell loop, one at a time   {loop:7.1f} s  {200 / loop:6.1f} files/s")
print(f"  xargs -P 2                  {xargs:7.1f} s  {200 / xargs:6.1f} files/s")
print(f"  delone batch -j 2           {batch:7.1f} s  {200 / batch:6.1f} files/s  ({loop / batch:.2f}x the loop, {xargs / batch:.2f}x xargs)")
PY
