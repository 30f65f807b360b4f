#!/usr/bin/env bash
# Issue 19's benchmarks, whole processes through the CLI on this machine:
#  1. voronoi.diagram with 1k and 10k sites on an ellipsoid of 1.31M triangles and on armadillo
#     refined twice by Loop (832k), for a geodesic metric, the SEG normal lift and
#     Labelle-Shewchuk: time, output size, orphans;
#  2. voronoi.fit_embedding on distance graphs of 11, 100 and 1000 edges: time, relative error;
#  3. remesh.enet at 5k and 20k vertices on armadillo, fandisk and elephant under the curvature,
#     anisotropic and seg metrics: time, Hausdorff (relative to the diagonal), minimum angle,
#     mean aspect ratio. geogram is not a Debian package; its numbers (vorpalite
#     remesh:anisotropy=1, measured by the issue's author on this kind of machine) are quoted in
#     bench/README.md beside these.
# Usage: bash bench/voronoi_bench.sh [BUILD_DIR]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
cli="$build/bin/delone"
meshes="$build/testdata/data/meshes"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
py=/usr/bin/python3
timed() { # label command... : prints the label, the seconds and the command's report file
  local label="$1"; shift
  local t0 t1
  t0=$EPOCHREALTIME
  "$@" >/dev/null
  t1=$EPOCHREALTIME
  echo "$label $(awk "BEGIN { print $t1 - $t0 }")"
}

"$build/bin/delone_bench_loop_refine" "$meshes/armadillo.off" "$tmp/arm2.ply" 2 >/dev/null
$py "$here/bench/make_ellipsoid.py" 8 "$tmp/ellipsoid8.off"
for model in ellipsoid8.off arm2.ply; do
echo "== voronoi.diagram on $model"
for sites in 1000 10000; do
  for metric in euclidean seg labelle_shewchuk; do
    line=$(timed "$metric $sites" "$cli" run voronoi.diagram -i "$tmp/$model" -o "$tmp/vd.ply" --set metric=$metric \
      --set site_count=$sites --progress none --report "$tmp/vd.json")
    $py - "$line" "$tmp/vd.json" <<'PY'
import json, sys
label, report = sys.argv[1], json.load(open(sys.argv[2]))["voronoi"]
metric, sites, seconds = label.split()
print(f"  {metric:17s} {sites:>6s} sites: {float(seconds):6.2f} s, surface {report['surface']['vertices']} vertices, "
      f"output {report['output']['triangles']} triangles, orphan cells {report['orphan_cells']}")
PY
  done
done
done

echo "== voronoi.fit_embedding"
for edges in 11 100 1000; do
  $py - "$edges" "$tmp/graph.json" <<'PY'
import json, math, random, sys
edges, out = int(sys.argv[1]), sys.argv[2]
random.seed(3)
# Points of the square, edges to near neighbours, lengths those of a surface in R^5.
n = max(6, int(round(edges / 2.5)))
pts = [[random.random(), random.random()] for _ in range(n)]
x = lambda p: (p[0], p[1], 0.25 * math.sin(2 * math.pi * p[0]), 0.25 * math.sin(2 * math.pi * p[1]), 0.2 * math.cos(math.pi * (p[0] + p[1])))
d = lambda a, b: math.dist(x(pts[a]), x(pts[b]))
pairs = sorted((math.dist(pts[a], pts[b]), a, b) for a in range(n) for b in range(a + 1, n))
E = [[a, b, d(a, b)] for _, a, b in pairs[:edges]]
json.dump({"points": pts, "edges": E}, open(out, "w"))
PY
  for m in 4 5; do
    line=$(timed "$edges $m" "$cli" run voronoi.fit_embedding -o "$tmp/fit.glb" --set graph_file="$tmp/graph.json" \
      --set dimension=$m --progress none --report "$tmp/fit.json")
    $py - "$line" "$tmp/fit.json" <<'PY'
import json, sys
label, r = sys.argv[1], json.load(open(sys.argv[2]))["fit"]
edges, m, seconds = label.split()
print(f"  {edges:>5s} edges, m = {m}: {float(seconds):5.2f} s, relative error {r['relative_error']:.4f}, "
      f"{r['iterations']} iterations, polygon inequality broken by {r['polygon_inequality']['violations']} edges")
PY
  done
done

echo "== remesh.enet: curvature, anisotropic, seg"
for model in armadillo fandisk elephant; do
  for n in 5000 20000; do
    for metric in curvature anisotropic seg; do
      line=$(timed "$model $n $metric" "$cli" run remesh.enet -i "$meshes/$model.off" -o "$tmp/r.ply" --set metric=$metric \
        --set vertices=$n --progress none --report "$tmp/r.json")
      $py - "$line" "$tmp/r.json" <<'PY'
import json, sys
label, r = sys.argv[1], json.load(open(sys.argv[2]))["remesh"]
model, n, metric, seconds = label.split()
print(f"  {model:9s} {n:>5s} {metric:11s}: {float(seconds):5.2f} s, Hausdorff {100 * r['hausdorff']['relative']:.3f} %, "
      f"min angle {r['min_angle']:5.2f}, mean aspect {r['aspect_ratio']['mean']:.2f}, vertices {r['vertices']}")
PY
    done
  done
done
