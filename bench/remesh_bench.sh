#!/usr/bin/env bash
# remesh.enet against CGAL's isotropic_remeshing and Mesh_3 (facet criteria only), each tuned
# to the same vertex count, on the same inputs: time, vertices, minimum angle, share of
# triangles under 20 degrees, topology kept, and the two-sided Hausdorff distance relative to
# the input's bounding-box diagonal, all measured by Delone's measure plugin on the written
# outputs (the same measurement for every tool).
# Usage: bash bench/remesh_bench.sh [BUILD_DIR] [MODELS] [COUNTS]
#   MODELS: names in libcgal-demo's data/meshes (without .off) or "torus"; default
#           "armadillo elephant fandisk torus"; COUNTS default "5000 20000".
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
models="${2:-armadillo elephant fandisk torus}"
counts="${3:-5000 20000}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cli="$build/bin/delone"
py=/usr/bin/python3

input_of() { # model -> path
  if [ "$1" = torus ]; then
    # A torus (R 1, r 0.35), 400 x 160, written with Python: an analytic surface with known genus.
    $py - "$tmp/torus.off" <<'PY'
import math, sys
n, m, R, r = 400, 160, 1.0, 0.35
with open(sys.argv[1], "w") as f:
    f.write("OFF\n%d %d 0\n" % (n * m, 2 * n * m))
    for i in range(n):
        for j in range(m):
            u, v = 2 * math.pi * i / n, 2 * math.pi * j / m
            f.write("%.17g %.17g %.17g\n" % ((R + r * math.cos(v)) * math.cos(u), (R + r * math.cos(v)) * math.sin(u), r * math.sin(v)))
    idx = lambda i, j: (i % n) * m + (j % m)
    for i in range(n):
        for j in range(m):
            f.write("3 %d %d %d\n" % (idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)))
            f.write("3 %d %d %d\n" % (idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)))
PY
    echo "$tmp/torus.off"
  elif [ -f "$1" ]; then
    echo "$1"
  else
    echo "$build/testdata/data/meshes/$1.off"
  fi
}

measure() { # output input -> "vertices | min angle | under 20 | genus | Hausdorff"
  "$cli" run measure.quality -i "$1" --report "$tmp/q.json" --progress none >/dev/null
  "$cli" run measure.hausdorff -i "$1" -i "$2" --set samples=200000 --report "$tmp/h.json" --progress none >/dev/null
  $py -c "import json; q=json.load(open('$tmp/q.json')); h=json.load(open('$tmp/h.json'))['hausdorff']
hist=q['quality']['min_angle_histogram']; hist=hist['counts'] if isinstance(hist, dict) else hist; t=sum(hist)
print('%d | %.1f | %.2f%% | %s | %.3f%%' % (q['quality']['vertices'], q['quality']['min_angle'], 100.0*sum(hist[:2])/max(t,1), q['topology']['genus'], 100*h['relative']))"
}

echo "| model | n | tool | seconds | vertices | min angle | under 20 deg | genus | Hausdorff / diag |"
echo "|---|---|---|---|---|---|---|---|---|"
for model in $models; do
  mesh=$(input_of "$model")
  name=$(basename "$mesh" .off)
  for n in $counts; do
    for metric in curvature isophotic euclidean; do
      "$cli" run remesh.enet -i "$mesh" -o "$tmp/delone.off" --set metric=$metric --set vertices=$n \
        --set hausdorff_samples=0 --report "$tmp/d.json" --progress none >/dev/null
      t=$($py -c "import json; print(round(json.load(open('$tmp/d.json'))['timings']['total'], 2))")
      echo "| $name | $n | Delone $metric | $t | $(measure "$tmp/delone.off" "$mesh") |"
    done
    for mode in isotropic mesh3; do
      out=$("$build/bin/delone_bench_remesh_cgal" "$mesh" $mode "$n" "$tmp/peer.off")
      t=$($py -c "import json,sys; print(json.loads(sys.argv[1])['seconds'])" "$out")
      label=$([ $mode = isotropic ] && echo "CGAL isotropic_remeshing" || echo "CGAL Mesh_3")
      echo "| $name | $n | $label | $t | $(measure "$tmp/peer.off" "$mesh") |"
    done
  done
done
