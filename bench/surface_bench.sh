#!/usr/bin/env bash
# surface.mesh against CGAL's Mesh_3 (Polyhedral_mesh_domain_3, facet criteria only, manifold
# criterion, no optimisers), sequential and parallel, at equal criteria: angle 30, size and
# distance (= size / 10) relative to the bounding-box diagonal. Time (the median and the fastest
# of REPEATS runs of each tool, run in turn, as this machine's timings vary by 20-30% between
# runs), size,
# minimum angle and the two-sided Hausdorff distance (measure.hausdorff) of each output to the
# input (and the mean distances either way: the maximum is set by single spots), and the speed-up of Delone over each CGAL mode.
# Usage: bash bench/surface_bench.sh [BUILD_DIR] [RELATIVE_SIZES] [MESHES] [REPEATS]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
sizes="${2:-0.02 0.005 0.0032}"
meshes="${3:-armadillo}"
repeats="${4:-3}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cli="$build/bin/delone"
median() { /usr/bin/python3 -c "import statistics,sys; print(round(statistics.median(map(float, sys.argv[1:])), 3))" "$@"; }
fastest() { /usr/bin/python3 -c "import sys; print(round(min(map(float, sys.argv[1:])), 3))" "$@"; }
echo "| model | relative size | tool | seconds (median of $repeats) | speed-up of Delone | fastest run | speed-up, fastest runs | vertices | min angle | manifold | genus | Hausdorff | mean output to input | mean input to output |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for name in $meshes; do
  mesh="$build/testdata/data/meshes/$name.off"
  diag=$("$cli" info --json "$mesh" | /usr/bin/python3 -c "import json,sys,math; b=json.load(sys.stdin)['bbox']; print(math.dist(b['min'], b['max']))")
  measure() { # file -> "vertices | min_angle | manifold | genus | hausdorff"
    "$cli" run measure.quality -i "$1" --report "$tmp/q.json" >/dev/null 2>&1
    "$cli" run measure.hausdorff -i "$1" -i "$mesh" --set samples=200000 --report "$tmp/h.json" >/dev/null
    /usr/bin/python3 -c "import json; q=json.load(open('$tmp/q.json')); h=json.load(open('$tmp/h.json'))
H=h['hausdorff']; print(' | '.join(map(str, [q['quality']['vertices'], round(q['quality']['min_angle'], 2), q['topology']['manifold'], q['topology'].get('genus', '-'), '%.4g' % H['max'], '%.4g' % H['a_to_b']['mean'], '%.4g' % H['b_to_a']['mean']])))"
  }
  for rel in $sizes; do
    size=$(/usr/bin/python3 -c "print($rel * $diag)")
    dist=$(/usr/bin/python3 -c "print($rel * $diag / 10)")
    td=() ts=() tp=()
    for ((k = 0; k < repeats; ++k)); do
      "$cli" run surface.mesh -i "$mesh" -o "$tmp/delone.off" --set size="$rel" --set distance="$(/usr/bin/python3 -c "print($rel / 10)")" \
        --set hausdorff_samples=0 --report "$tmp/d.json" --progress none >/dev/null
      td+=("$(/usr/bin/python3 -c "import json; print(json.load(open('$tmp/d.json'))['timings']['total'])")")
      out=$("$build/bin/delone_bench_surface_cgal" "$mesh" 30 "$size" "$dist" "$tmp/cgal_sequential.off" sequential)
      ts+=("$(/usr/bin/python3 -c "import json,sys; print(json.loads(sys.argv[1])['seconds'])" "$out")")
      out=$("$build/bin/delone_bench_surface_cgal" "$mesh" 30 "$size" "$dist" "$tmp/cgal_parallel.off" parallel)
      tp+=("$(/usr/bin/python3 -c "import json,sys; print(json.loads(sys.argv[1])['seconds'])" "$out")")
    done
    d=$(median "${td[@]}") s=$(median "${ts[@]}") p=$(median "${tp[@]}")
    d1=$(fastest "${td[@]}") s1=$(fastest "${ts[@]}") p1=$(fastest "${tp[@]}")
    ratio() { /usr/bin/python3 -c "print(round($1 / $2, 2))"; }
    echo "| $name | $rel | Delone | $d | | $d1 | | $(measure "$tmp/delone.off") |"
    echo "| $name | $rel | CGAL Mesh_3 sequential | $s | $(ratio "$s" "$d")x | $s1 | $(ratio "$s1" "$d1")x | $(measure "$tmp/cgal_sequential.off") |"
    echo "| $name | $rel | CGAL Mesh_3 parallel | $p | $(ratio "$p" "$d")x | $p1 | $(ratio "$p1" "$d1")x | $(measure "$tmp/cgal_parallel.off") |"
  done
done
