#!/usr/bin/env bash
# Runs every benchmark against its peer on the same input in one go; prints markdown tables.
# Usage: bash bench/run.sh [BUILD_DIR]   (after scripts/build.sh; Open3D: apt-get install python3-open3d)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
meshes="$build/testdata/data/meshes"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
echo "## Surface oracle: Embree (Delone) vs CGAL AABB tree, $(nproc) threads"
"$build/bin/delone_bench_oracle" "$meshes/armadillo.off" 1000000
for levels in 2 3; do
  echo
  echo "## glTF I/O, armadillo split 1-to-4 $levels times: Delone"
  "$build/bin/delone_bench_gltf" "$meshes/armadillo.off" "$tmp" "$levels"
  if /usr/bin/python3 -c "import open3d" 2>/dev/null; then
    echo
    echo "## glTF I/O, same files: Open3D $(/usr/bin/python3 -c 'import open3d; print(open3d.__version__)')"
    /usr/bin/python3 "$here/bench/gltf_peer_open3d.py" "$tmp"
  fi
done
echo
echo "## remesh.enet vs CGAL isotropic_remeshing and Mesh_3"
bash "$here/bench/remesh_bench.sh" "$build"
echo
echo "## remesh.enet on large inputs"
bash "$here/bench/remesh_large.sh" "$build"
echo
echo "## mesh.repair vs CGAL PMP soup repair"
bash "$here/bench/repair_bench.sh" "$build"
echo
echo "## Batch runs and reliability (issue 21): cancellation and progress, peak memory, batch throughput"
"$build/bin/delone_bench_cancellation" "$meshes" || true
bash "$here/bench/memory_bench.sh" "$build"
bash "$here/bench/batch_bench.sh" "$build"
