#!/usr/bin/env bash
# A large input remeshed to 20k vertices: libcgal-demo meshes split 1-to-4 twice (armadillo:
# 832k triangles; refined_elephant: 1.42M), through remesh.enet (curvature metric; time without
# the report's own Hausdorff measurement, as the peers have none) and CGAL's isotropic
# remeshing and Mesh_3 (sequential and parallel), each tuned to the count first.
# The timed runs are interleaved: REPEATS rounds (default 3), each one run of every tool in
# turn, so a slow spell of this machine (its speed drifts by 20-30 percent over minutes) falls
# on all tools alike; the median is reported, the fastest in brackets.
# Usage: REPEATS=3 bash bench/remesh_large.sh [BUILD_DIR] [TARGET]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
n="${2:-20000}"
repeats="${REPEATS:-3}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cli="$build/bin/delone"
peer="$build/bin/delone_bench_remesh_cgal"
py=/usr/bin/python3
modes="isotropic mesh3 mesh3-parallel mesh3-parallel-hugepages"
measure() {
  "$cli" run measure.quality -i "$1" --report "$tmp/q.json" --progress none >/dev/null
  "$cli" run measure.hausdorff -i "$1" -i "$2" --set samples=400000 --report "$tmp/h.json" --progress none >/dev/null
  $py -c "import json; q=json.load(open('$tmp/q.json')); h=json.load(open('$tmp/h.json'))['hausdorff']
hist=q['quality']['min_angle_histogram']['counts']; t=sum(hist)
print('%d | %.1f | %.2f%% | %s | %.3f%%' % (q['quality']['vertices'], q['quality']['min_angle'], 100.0*sum(hist[:2])/max(t,1), q['topology']['genus'], 100*h['relative']))"
}
# The last mode: Mesh_3 parallel on huge pages too, as the delone CLI runs (see hosts/cli).
run_peer() { # mode mesh out [repeats parameter]
  local tunables=""
  [ "$1" = mesh3-parallel-hugepages ] && tunables=glibc.malloc.hugetlb=1
  GLIBC_TUNABLES=$tunables "$peer" "$2" "${1%-hugepages}" "$n" "$3" "${@:4}"
}
median() { $py -c "import sys; t=sorted(map(float, sys.argv[1:])); print('%.2f (%.2f)' % (t[len(t)//2], t[0]))" "$@"; }
echo "| input | triangles | tool | seconds | vertices | min angle | under 20 deg | genus | Hausdorff / diag |"
echo "|---|---|---|---|---|---|---|---|---|"
for model in armadillo refined_elephant; do
  "$build/bin/delone_bench_split" "$build/testdata/data/meshes/$model.off" "$tmp/$model.off" 2 >/dev/null
  mesh="$tmp/$model.off"
  tris=$("$cli" info --json "$mesh" | $py -c "import json,sys; print(json.load(sys.stdin)['triangles'])")
  declare -A parameter=() times=()
  for mode in $modes; do # tuned once (the search's runs are not timed)
    parameter[$mode]=$(run_peer "$mode" "$mesh" "$tmp/p.off" 1 | $py -c "import json,sys; print(json.load(sys.stdin)['parameter'])")
  done
  for ((i = 0; i < repeats; i++)); do
    "$cli" run remesh.enet -i "$mesh" -o "$tmp/d.off" --set vertices=$n --set hausdorff_samples=0 \
      --report "$tmp/d.json" --progress none >/dev/null
    times[delone]+=" $($py -c "import json; print(json.load(open('$tmp/d.json'))['timings']['total'])")"
    for mode in $modes; do
      out=$(run_peer "$mode" "$mesh" "$tmp/$mode.off" 1 "${parameter[$mode]}")
      times[$mode]+=" $($py -c "import json,sys; print(json.loads(sys.argv[1])['seconds'])" "$out")"
    done
  done
  echo "| $model x16 | $tris | Delone curvature | $(median ${times[delone]}) | $(measure "$tmp/d.off" "$mesh") |"
  for mode in $modes; do
    echo "| $model x16 | $tris | CGAL $mode | $(median ${times[$mode]}) | $(measure "$tmp/$mode.off" "$mesh") |"
  done
  unset parameter times
done
