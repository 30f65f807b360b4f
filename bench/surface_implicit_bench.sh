#!/usr/bin/env bash
# surface.mesh's implicit domain against CGAL's implicit-surface meshing (Mesh_3 with
# Labeled_mesh_domain_3, and the 2D Surface_mesher), same functions and criteria: angle 30,
# size and distance (= size / 10) relative to the bounding ball's diameter. Time (meshing
# only), size, minimum angle, topology, and the two-sided Hausdorff distance
# (measure.hausdorff) to a reference: surface.mesh at a fiftieth of the size, whose vertices lie
# on the surface to 1e-12.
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
measure() { # file reference -> "| vertices | min angle | manifold, genus | hausdorff |"
  "$cli" run measure.quality -i "$1" --report "$tmp/q.json" >/dev/null
  "$cli" run measure.hausdorff -i "$1" -i "$2" --set samples=200000 --report "$tmp/h.json" >/dev/null
  $py -c "import json; q=json.load(open('$tmp/q.json')); h=json.load(open('$tmp/h.json'))
print('| %d | %.2f | %s, %s | %.3g |' % (q['quality']['vertices'], q['quality']['min_angle'], q['topology']['manifold'], q['topology']['genus'], h['hausdorff']['max']))"
}
echo "| surface | relative size | tool | seconds | vertices | min angle | manifold, genus | Hausdorff |"
echo "|---|---|---|---|---|---|---|---|"
for s in $surfaces; do
  for rel in $sizes; do
    fine=$($py -c "print($rel / 50)")
    "$cli" run surface.mesh --set domain=implicit --set surface="$s" --set size="$fine" \
      --set distance="$($py -c "print($fine / 10)")" -o "$tmp/ref.off" --progress none >/dev/null
    "$cli" run surface.mesh --set domain=implicit --set surface="$s" --set size="$rel" \
      --set distance="$($py -c "print($rel / 10)")" -o "$tmp/delone.off" --report "$tmp/d.json" --progress none >/dev/null
    read -r t diameter < <($py -c "import json; r=json.load(open('$tmp/d.json')); t=r['timings']
print(round(t['initialise'] + t['refine'], 3), r['surface']['size_bound'] / $rel)")
    echo "| $s | $rel | Delone | $t $(measure "$tmp/delone.off" "$tmp/ref.off")"
    size=$($py -c "print($rel * $diameter)")
    dist=$($py -c "print($rel * $diameter / 10)")
    for peer in mesh3 surface_mesher; do
      out=$("$build/bin/delone_bench_surface_implicit_cgal" "$s" $peer 30 "$size" "$dist" "$tmp/cgal.off")
      t=$($py -c "import json,sys; print(json.loads(sys.argv[1])['seconds'])" "$out")
      name=$($py -c "import json,sys; print(json.loads(sys.argv[1])['peer'])" "$out")
      echo "| $s | $rel | $name | $t $(measure "$tmp/cgal.off" "$tmp/ref.off")"
    done
  done
done
