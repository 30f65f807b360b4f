#!/usr/bin/env bash
# Peak memory (maximum resident set, /usr/bin/time -v) and time of remesh.enet, surface.mesh
# and normals.estimate on a 5.7M-triangle mesh (CGAL's refined_elephant, three Loop steps) and
# 5M points sampled from it, against CGAL on the same job: isotropic remeshing and Mesh_3 to
# the same vertex count, Mesh_3 at the same criteria, jet normals at the same k. Each run
# stops at MEMORY_BENCH_LIMIT seconds (default 600), its peak so far reported.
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

limit="${MEMORY_BENCH_LIMIT:-600}" # seconds each run may take
measure() { # label command...
  local label="$1" rc=0
  shift
  /usr/bin/time -v timeout "$limit" "$@" >"$tmp/out.txt" 2>"$tmp/time.txt" || rc=$?
  local rss wall
  rss=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$tmp/time.txt")
  wall=$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$tmp/time.txt")
  if [ "$rc" -eq 0 ]; then
    printf "  %-44s %8.0f MB  %10s\n" "$label" "$(awk -v k="$rss" 'BEGIN { print k / 1024 }')" "$wall"
  elif [ "$rc" -eq 124 ]; then
    printf "  %-44s %8.0f MB  stopped at the %s s limit (peak so far)\n" "$label" "$(awk -v k="$rss" 'BEGIN { print k / 1024 }')" "$limit"
  else
    printf "  %-44s failed (exit %s): %s\n" "$label" "$rc" "$(grep -v '^\s' "$tmp/time.txt" | tail -1)"
  fi
}

# The peers' first-guess lengths (as remesh_peers_cgal computes them) given, so each runs once
# instead of searching for the count.
area=$("$cli" run measure.quality -i "$tmp/big.ply" --progress none | python3 -c "import json,sys; print(json.load(sys.stdin)['quality']['area'])")
length=$(python3 -c "import math; print(math.sqrt($area / (0.866 * 50000)))")
size=$(python3 -c "print(0.6 * $length)")
echo "remesh to 50,000 vertices"
measure "delone remesh.enet" "$cli" run remesh.enet -i "$tmp/big.ply" -o "$tmp/r.glb" --set vertices=50000 --progress none --report "$tmp/r.json"
measure "CGAL isotropic_remeshing" "$build/bin/delone_bench_remesh_cgal" "$tmp/big.off" isotropic 50000 "$tmp/c.off" 1 "$length"
measure "CGAL Mesh_3 (facet criteria)" "$build/bin/delone_bench_remesh_cgal" "$tmp/big.off" mesh3 50000 "$tmp/c.off" 1 "$size"
echo "surface mesh at angle 30, size 0.005, distance 0.0005 (of the diagonal)"
measure "delone surface.mesh" "$cli" run surface.mesh -i "$tmp/big.ply" -o "$tmp/s.glb" --set size=0.005 --set distance=0.0005 --progress none --report "$tmp/s.json"
measure "CGAL Mesh_3 (manifold)" "$build/bin/delone_bench_surface_cgal" "$tmp/big.off" 30 0.005 0.0005 "$tmp/c.off"
echo "normals of 5M points, k = 18"
measure "delone normals.estimate (defaults)" "$cli" run normals.estimate -i "$tmp/points.xyz" -o "$tmp/n.ply" --progress none --report "$tmp/n.json"
measure "delone normals.estimate (jet, k 18)" "$cli" run normals.estimate -i "$tmp/points.xyz" -o "$tmp/n.ply" --set method=jet --set k=18 --progress none --report "$tmp/n.json"
measure "CGAL jet_estimate_normals (k 18)" "$build/bin/delone_bench_normals_cgal" "$tmp/points.xyz" jet 18
