#!/usr/bin/env bash
# Normal estimation, Delone against CGAL (pca, jet, vcm + mst_orient_normals) and Open3D
# (estimate_normals + orient_normals_consistent_tangent_plane) on identical point files
# sampled from armadillo with reference normals. Prints one JSON line per run.
# Usage: bash bench/normals_bench.sh [BUILD_DIR] [SIZES] [NOISES]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
sizes="${2:-100000 1000000}"
noises="${3:-0 0.001 0.005}"
mesh="$build/testdata/data/meshes/armadillo.off"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
delone_run() { # file method k -> JSON line with the engine's stage timings (I/O excluded)
  "$build/bin/delone" run normals.estimate -i "$1" -o "$tmp/out.xyz" --set method="$2" --set k="$3" \
    --report "$tmp/r.json" --progress none
  /usr/bin/python3 - "$tmp/r.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); n = r["normals"]; t = r["timings"]; ref = n["reference"]
print(json.dumps({"peer": "Delone " + n["method"], "points": n["points"], "k": n["k"],
  "estimate_s": round(t.get("neighbours", 0) + t["estimate"], 3), "orient_s": round(t["orient"], 3),
  "unoriented": n["unoriented"], "mean_error_degrees": round(ref["mean_error_degrees"], 2),
  "p90_error_degrees": round(ref["p90_error_degrees"], 2), "oriented_like_reference": round(ref["oriented_like_reference"], 4)}))
PY
}
for n in $sizes; do
  for noise in $noises; do
    f="$tmp/armadillo_${n}_${noise}.xyz"
    "$build/bin/delone_bench_make_points" "$mesh" "$n" "$noise" 0 "$f" >/dev/null
    echo "# armadillo, $n points, noise $noise of the diagonal"
    delone_run "$f" pca 18
    delone_run "$f" jet 18
    delone_run "$f" robust 18
    delone_run "$f" pca 48
    delone_run "$f" robust 48
    "$build/bin/delone_bench_normals_cgal" "$f" pca 18
    "$build/bin/delone_bench_normals_cgal" "$f" jet 18
    if [ "$noise" = "0.001" ]; then
      # VCM by radii: offset 3 and convolution 2 average spacings (the overload taking a
      # neighbour count is broken in CGAL 5.5); 18 neighbours for the MST orientation.
      "$build/bin/delone_bench_normals_cgal" "$f" vcm 18
    fi
    /usr/bin/python3 "$here/bench/normals_peer_open3d.py" "$f" 18 2>/dev/null | grep peer
  done
done
