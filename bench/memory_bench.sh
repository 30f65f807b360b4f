#!/usr/bin/env bash
# Peak memory (maximum resident set, /usr/bin/time -v) and time of remesh.enet, surface.mesh
# and normals.estimate on a 5.7M-triangle mesh (CGAL's refined_elephant, three Loop steps) and
# 5M points sampled from it, against CGAL on the same job: isotropic remeshing and Mesh_3 to
# the same vertex count, Mesh_3 at the same criteria, jet normals at the same k.
# Usage: bash bench/memory_bench.sh [BUILD_DIR]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cli="$build/bin/delone"
meshes="$build/testdata/data/meshes"

"$build/bin/delone_bench_loop_refine" "$meshes/refined_elephant.off" "$tmp/big.off" 3 >/dev/null
"$cli" convert "$tmp/big.off" "$tmp/big.ply" >/dev/null
"$build/bin/delone_bench_make_points" "$tmp/big.ply" 5000000 0.0005 0 "$tmp/points.xyz" >/dev/null
echo "input: $("$cli" info "$tmp/big.ply" | head -1); 5,000,000 points (noise 0.05% of the diagonal)"

measure() { # label command...
  local label="$1"
  shift
  if /usr/bin/time -v "$@" >"$tmp/out.txt" 2>"$tmp/time.txt"; then
    local rss wall
    rss=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$tmp/time.txt")
    wall=$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$tmp/time.txt")
    printf "  %-44s %8.0f MB  %10s\n" "$label" "$(echo "$rss / 1024" | bc -l)" "$wall"
  else
    printf "  %-44s failed: %s\n" "$label" "$(tail -2 "$tmp/time.txt" | head -1)"
  fi
}

echo "remesh to 50,000 vertices"
measure "delone remesh.enet" "$cli" run remesh.enet -i "$tmp/big.ply" -o "$tmp/r.glb" --set vertices=50000 --progress none --report "$tmp/r.json"
measure "CGAL isotropic_remeshing" "$build/bin/delone_bench_remesh_cgal" "$tmp/big.off" isotropic 50000 "$tmp/c.off"
measure "CGAL Mesh_3 (facet criteria)" "$build/bin/delone_bench_remesh_cgal" "$tmp/big.off" mesh3 50000 "$tmp/c.off"
echo "surface mesh at angle 30, size 0.005, distance 0.0005 (of the diagonal)"
measure "delone surface.mesh" "$cli" run surface.mesh -i "$tmp/big.ply" -o "$tmp/s.glb" --set size=0.005 --set distance=0.0005 --progress none --report "$tmp/s.json"
measure "CGAL Mesh_3 (manifold)" "$build/bin/delone_bench_surface_cgal" "$tmp/big.off" 30 0.005 0.0005 "$tmp/c.off"
echo "normals of 5M points, k = 18"
measure "delone normals.estimate (defaults)" "$cli" run normals.estimate -i "$tmp/points.xyz" -o "$tmp/n.ply" --progress none --report "$tmp/n.json"
measure "delone normals.estimate (jet, k 18)" "$cli" run normals.estimate -i "$tmp/points.xyz" -o "$tmp/n.ply" --set method=jet --set k=18 --progress none --report "$tmp/n.json"
measure "CGAL jet_estimate_normals (k 18)" "$build/bin/delone_bench_normals_cgal" "$tmp/points.xyz" jet 18
