#!/usr/bin/env bash
# A large input remeshed to 20k vertices: libcgal-demo meshes split 1-to-4 twice (armadillo:
# 832k triangles; refined_elephant: 1.42M), through remesh.enet (curvature metric; time without
# the report's own Hausdorff measurement, as the peers have none) and CGAL's isotropic
# remeshing and Mesh_3 (sequential and parallel), each tuned to the count.
# Each tool runs REPEATS times (default 3) at its tuned setting; the median is reported (this
# machine's speed drifts by 20-30 percent over minutes), the fastest in brackets.
# Usage: REPEATS=3 bash bench/remesh_large.sh [BUILD_DIR] [TARGET]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
n="${2:-20000}"
repeats="${REPEATS:-3}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cli="$build/bin/delone"
py=/usr/bin/python3
measure() {
  "$cli" run measure.quality -i "$1" --report "$tmp/q.json" --progress none >/dev/null
  "$cli" run measure.hausdorff -i "$1" -i "$2" --set samples=400000 --report "$tmp/h.json" --progress none >/dev/null
  $py -c "import json; q=json.load(open('$tmp/q.json')); h=json.load(open('$tmp/h.json'))['hausdorff']
hist=q['quality']['min_angle_histogram']['counts']; t=sum(hist)
print('%d | %.1f | %.2f%% | %s | %.3f%%' % (q['quality']['vertices'], q['quality']['min_angle'], 100.0*sum(hist[:2])/max(t,1), q['topology']['genus'], 100*h['relative']))"
}
echo "| input | triangles | tool | seconds | vertices | min angle | under 20 deg | genus | Hausdorff / diag |"
echo "|---|---|---|---|---|---|---|---|---|"
for model in armadillo refined_elephant; do
  "$build/bin/delone_bench_split" "$build/testdata/data/meshes/$model.off" "$tmp/$model.off" 2 >/dev/null
  mesh="$tmp/$model.off"
  tris=$("$cli" info --json "$mesh" | $py -c "import json,sys; print(json.load(sys.stdin)['triangles'])")
  times=()
  for ((i = 0; i < repeats; i++)); do
    "$cli" run remesh.enet -i "$mesh" -o "$tmp/d.off" --set vertices=$n --set hausdorff_samples=0 \
      --report "$tmp/d.json" --progress none >/dev/null
    times+=("$($py -c "import json; print(json.load(open('$tmp/d.json'))['timings']['total'])")")
  done
  t=$($py -c "import sys; t=sorted(map(float, sys.argv[1:])); print('%.2f (%.2f)' % (t[len(t)//2], t[0]))" "${times[@]}")
  echo "| $model x16 | $tris | Delone curvature | $t | $(measure "$tmp/d.off" "$mesh") |"
  # The last row: Mesh_3 parallel on huge pages too, as the delone CLI runs (see hosts/cli).
  for mode in isotropic mesh3 mesh3-parallel mesh3-parallel-hugepages; do
    tunables=""
    [ "$mode" = mesh3-parallel-hugepages ] && tunables=glibc.malloc.hugetlb=1
    out=$(GLIBC_TUNABLES=$tunables "$build/bin/delone_bench_remesh_cgal" "$mesh" "${mode%-hugepages}" "$n" "$tmp/p.off" "$repeats")
    t=$($py -c "import json,sys; r=json.loads(sys.argv[1]); print('%.2f (%.2f)' % (r['seconds'], r['fastest']))" "$out")
    echo "| $model x16 | $tris | CGAL $mode | $t | $(measure "$tmp/p.off" "$mesh") |"
  done
done
