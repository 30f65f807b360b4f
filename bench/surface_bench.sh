#!/usr/bin/env bash
# surface.mesh against CGAL's Mesh_3 (Polyhedral_mesh_domain_3, facet criteria only, manifold
# criterion, no optimisers), sequential and parallel, on armadillo at equal criteria: angle 30,
# size and distance (= size / 10) relative to the bounding-box diagonal. Time, size, minimum
# angle and the two-sided Hausdorff distance (measure.hausdorff) of each output to the input.
# Usage: bash bench/surface_bench.sh [BUILD_DIR] [RELATIVE_SIZES]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
sizes="${2:-0.02 0.005 0.0032}"
mesh="$build/testdata/data/meshes/armadillo.off"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cli="$build/bin/delone"
diag=$("$cli" info --json "$mesh" | /usr/bin/python3 -c "import json,sys,math; b=json.load(sys.stdin)['bbox']; print(math.dist(b['min'], b['max']))")
measure() { # file -> "vertices min_angle hausdorff"
  "$cli" run measure.quality -i "$1" --report "$tmp/q.json" >/dev/null
  "$cli" run measure.hausdorff -i "$1" -i "$mesh" --set samples=200000 --report "$tmp/h.json" >/dev/null
  /usr/bin/python3 -c "import json; q=json.load(open('$tmp/q.json')); h=json.load(open('$tmp/h.json'))
print(q['quality']['vertices'], round(q['quality']['min_angle'], 2), q['topology']['manifold'], q['topology']['genus'], '%.4g' % h['hausdorff']['max'])"
}
echo "| relative size | tool | seconds | vertices | min angle | manifold | genus | Hausdorff |"
echo "|---|---|---|---|---|---|---|---|"
for rel in $sizes; do
  size=$(/usr/bin/python3 -c "print($rel * $diag)")
  dist=$(/usr/bin/python3 -c "print($rel * $diag / 10)")
  "$cli" run surface.mesh -i "$mesh" -o "$tmp/delone.off" --set size="$rel" --set distance="$(/usr/bin/python3 -c "print($rel / 10)")" --set hausdorff_samples=0 \
    --report "$tmp/d.json" --progress none >/dev/null
  t=$(/usr/bin/python3 -c "import json; print(round(json.load(open('$tmp/d.json'))['timings']['total'], 3))")
  echo "| $rel | Delone | $t | $(measure "$tmp/delone.off" | tr ' ' '|' | sed 's/|/ | /g') |"
  for mode in sequential parallel; do
    out=$("$build/bin/delone_bench_surface_cgal" "$mesh" 30 "$size" "$dist" "$tmp/cgal.off" $mode)
    t=$(/usr/bin/python3 -c "import json,sys; print(json.loads(sys.argv[1])['seconds'])" "$out")
    echo "| $rel | CGAL Mesh_3 $mode | $t | $(measure "$tmp/cgal.off" | tr ' ' '|' | sed 's/|/ | /g') |"
  done
done
