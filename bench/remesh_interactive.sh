#!/usr/bin/env bash
# remesh.enet at everyday sizes against CGAL Mesh_3, whole processes (issue 22, item 1): the
# `delone` CLI with its defaults (its report's own Hausdorff distance included) and the Mesh_3
# driver (read, AABB tree, mesh, write) at the same vertex count. Mesh_3 is tuned to the count
# first (not timed); then REPEATS interleaved rounds, one run of each tool per round, so a slow
# spell of this machine falls on both; the median wall time of each and their ratio. Every
# output measured the same way: vertices, minimum angle, two-sided Hausdorff distance (200k
# samples a side) relative to the bounding-box diagonal.
# Usage: REPEATS=3 bash bench/remesh_interactive.sh [BUILD_DIR] [MODELS] [COUNTS] [DELONE_SETTINGS]
#   MODELS default "armadillo", COUNTS default "5000 20000"; DELONE_SETTINGS e.g. "resolution=2.5".
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
models="${2:-armadillo}"
counts="${3:-5000 20000}"
settings="${4:-}"
repeats="${REPEATS:-3}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cli="$build/bin/delone"
peer="$build/bin/delone_bench_remesh_cgal"
py=/usr/bin/python3
extra=()
for s in $settings; do extra+=(--set "$s"); done

wall() { # command... -> seconds (whole process)
  local t0 t1
  t0=$(date +%s.%N)
  "$@" >/dev/null 2>&1
  t1=$(date +%s.%N)
  $py -c "print(round($t1 - $t0, 3))"
}

measure() { # output input -> "vertices | min angle | Hausdorff"
  "$cli" run measure.quality -i "$1" --report "$tmp/q.json" --progress none >/dev/null
  "$cli" run measure.hausdorff -i "$1" -i "$2" --set samples=200000 --report "$tmp/h.json" --progress none >/dev/null
  $py -c "import json; q=json.load(open('$tmp/q.json'))['quality']; h=json.load(open('$tmp/h.json'))['hausdorff']
print('%d | %.1f | %.3f%%' % (q['vertices'], q['min_angle'], 100*h['relative']))"
}

median() { $py -c "import statistics,sys; print(round(statistics.median(map(float, sys.argv[1:])), 3))" "$@"; }

echo "| model | n | Delone s (median of $repeats) | Mesh_3 s | Delone / Mesh_3 | Delone vertices, min angle, Hausdorff | Mesh_3 vertices, min angle, Hausdorff |"
echo "|---|---|---|---|---|---|---|"
for model in $models; do
  mesh="$build/testdata/data/meshes/$model.off"
  [ -f "$model" ] && mesh="$model"
  for n in $counts; do
    parameter=$("$peer" "$mesh" mesh3 "$n" "$tmp/m.off" | $py -c "import json,sys; print(json.load(sys.stdin)['parameter'])")
    d=() m=()
    for ((i = 0; i < repeats; i++)); do
      d+=("$(wall "$cli" run remesh.enet -i "$mesh" -o "$tmp/d.off" --set vertices="$n" "${extra[@]}" --progress none --report "$tmp/d.json")")
      m+=("$(wall "$peer" "$mesh" mesh3 "$n" "$tmp/m.off" 1 "$parameter")")
    done
    ds=$(median "${d[@]}") ms=$(median "${m[@]}")
    ratio=$($py -c "print(round($ds / $ms, 2))")
    echo "| $model | $n | $ds | $ms | ${ratio}x | $(measure "$tmp/d.off" "$mesh") | $(measure "$tmp/m.off" "$mesh") |"
  done
done
