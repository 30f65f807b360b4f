#!/usr/bin/env bash
# mesh.repair's algorithm against CGAL PMP's soup repair (repair_polygon_soup,
# orient_polygon_soup, polygon_soup_to_polygon_mesh, duplicate_non_manifold_vertices), same
# input, one process: armadillo split 1-to-4 twice and cut into an 832k-triangle soup, and
# assimp's 2CylinderEngine (split vertices, repeated-vertex faces, non-manifold vertices).
# Usage: bash bench/repair_bench.sh BUILD_DIR [REPEATS]
set -euo pipefail
build="$1"; repeats="${2:-5}"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
"$build/bin/delone_bench_split" "$build/testdata/data/meshes/armadillo.off" "$work/arm16.off" 2 >/dev/null
"$build/bin/delone_bench_repair_cgal" "$work/arm16.off" --soup "$repeats"
"$build/bin/delone_bench_repair_cgal" /usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb "$repeats"
