#!/usr/bin/env bash
# surface.mesh's implicit domain against CGAL's implicit-surface meshing (Mesh_3 with
# Labeled_mesh_domain_3, and the 2D Surface_mesher), same functions and criteria: angle 30,
# size and distance (= size / 10) relative to the bounding ball's diameter. Time (meshing
# only), size, minimum angle, topology, and the distance to the surface: the largest
# first-order |f| / |grad f| over the vertices and 200k points on the triangles, measured the
# same way for every output by the CGAL driver's measure mode.
# Usage: bash bench/surface_implicit_bench.sh [BUILD_DIR] [SURFACES] [RELATIVE_SIZES]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
surfaces="${2:-sphere torus genus3}"
sizes="${3:-0.02 0.005}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cli="$build/bin/delone"
py=/usr/bin/python3
measure() { # surface file -> "| vertices | min angle | manifold, genus | distance |"
  "$cli" run measure.quality -i "$2" --report "$tmp/q.json" >/dev/null
  d=$("$build/bin/delone_bench_surface_implicit_cgal" "$1" measure "$2")
  $py -c "import json; q=json.load(open('$tmp/q.json'))
print('| %d | %.2f | %s, %s | %.3g |' % (q['quality']['vertices'], q['quality']['min_angle'], q['topology']['manifold'], q['topology']['genus'], $d))"
}
echo "| surface | relative size | tool | seconds | vertices | min angle | manifold, genus | distance to surface |"
echo "|---|---|---|---|---|---|---|---|"
for s in $surfaces; do
  for rel in $sizes; do
    "$cli" run surface.mesh --set domain=implicit --set surface="$s" --set size="$rel" \
      --set distance="$($py -c "print($rel / 10)")" -o "$tmp/delone.off" --report "$tmp/d.json" --progress none >/dev/null
    read -r t diameter < <($py -c "import json; r=json.load(open('$tmp/d.json')); t=r['timings']
print(round(t['initialise'] + t['refine'], 3), r['surface']['size_bound'] / $rel)")
    echo "| $s | $rel | Delone | $t $(measure "$s" "$tmp/delone.off")"
    size=$($py -c "print($rel * $diameter)")
    dist=$($py -c "print($rel * $diameter / 10)")
    for peer in mesh3 surface_mesher; do
      out=$("$build/bin/delone_bench_surface_implicit_cgal" "$s" $peer 30 "$size" "$dist" "$tmp/cgal.off")
      t=$($py -c "import json,sys; print(json.loads(sys.argv[1])['seconds'])" "$out")
      name=$($py -c "import json,sys; print(json.loads(sys.argv[1])['peer'])" "$out")
      echo "| $s | $rel | $name | $t $(measure "$s" "$tmp/cgal.off")"
    done
  done
done
