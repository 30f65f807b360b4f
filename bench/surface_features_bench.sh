#!/usr/bin/env bash
# surface.mesh with crease protection (feature_angle=60) against CGAL 5.5's Mesh_3 with
# Polyhedral_mesh_domain_with_features_3 and detect_features(60), edge_size = size (issue 18),
# at angle 30, size and distance relative to the diagonal; REPEATS runs each in turn, median
# and fastest. Crease coverage: bench/crease_coverage.py (the input's creases not within the
# distance bound of an output edge lying on them, relative to the diagonal).
# Usage: bash bench/surface_features_bench.sh [BUILD_DIR] [MESHES] [SIZE] [DISTANCE] [REPEATS]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"; meshes="${2:-fandisk}"; rel="${3:-0.01}"; drel="${4:-0.001}"; repeats="${5:-3}"
cli="$build/bin/delone"; tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
py() { /usr/bin/python3 -c "$@"; }
stat() { py "import statistics,sys; v=list(map(float, sys.argv[1:])); print(round(statistics.median(v), 3), '|', round(min(v), 3))" "$@"; }
echo "| model | tool | seconds (median of $repeats) | fastest | vertices | min angle | closed manifold | crease uncovered (of diagonal) |"
echo "|---|---|---|---|---|---|---|---|"
for name in $meshes; do
  mesh="$build/testdata/data/meshes/$name.off"
  diag=$("$cli" info --json "$mesh" | py "import json,sys,math; b=json.load(sys.stdin)['bbox']; print(math.dist(b['min'], b['max']))")
  size=$(py "print($rel * $diag)"); dist=$(py "print($drel * $diag)")
  td=() tc=()
  for ((k = 0; k < repeats; ++k)); do
    "$cli" run surface.mesh -i "$mesh" -o "$tmp/d.off" --set feature_angle=60 --set size="$rel" --set distance="$drel" \
      --set hausdorff_samples=0 --report "$tmp/d.json" --progress none >/dev/null
    td+=("$(py "import json; print(json.load(open('$tmp/d.json'))['timings']['total'])")")
    out=$("$build/bin/delone_bench_surface_cgal" "$mesh" 30 "$size" "$dist" "$tmp/c.off" features)
    tc+=("$(py "import json,sys; print(json.loads(sys.argv[1])['seconds'])" "$out")")
  done
  row() {
    "$cli" run measure.quality -i "$1" --report "$tmp/q.json" >/dev/null 2>&1
    cov=$(/usr/bin/python3 "$here/bench/crease_coverage.py" "$mesh" "$1" 60 "$drel")
    py "import json,sys; q=json.load(open('$tmp/q.json')); c=json.loads(sys.argv[1]); t=q['topology']
print(q['quality']['vertices'], '|', round(q['quality']['min_angle'], 2), '|', t['closed'] and t['manifold'], '|', '%.5f' % c['uncovered_relative'])" "$cov"
  }
  echo "| $name | Delone (feature_angle 60) | $(stat "${td[@]}") | $(row "$tmp/d.off") |"
  echo "| $name | CGAL Mesh_3 with features | $(stat "${tc[@]}") | $(row "$tmp/c.off") |"
  py "import statistics; print('speed-up (medians): %.2fx' % (statistics.median([$(IFS=,; echo "${tc[*]}")]) / statistics.median([$(IFS=,; echo "${td[*]}")])))"
done
