#!/usr/bin/env bash
# surface.mesh against CGAL 5.5's Mesh_3 (Polyhedral_mesh_domain_3, facet criteria, manifold
# criterion, no optimisers), sequential and parallel, on every closed 2-manifold mesh of CGAL's
# demo data at angle 30, size 0.01 and distance 0.001 relative to the bounding-box diagonal
# (issue 18). One run each, in turn. Delone's time is its report's total (oracle, input checks,
# refinement, output topology; no file I/O, hausdorff_samples=0); Mesh_3's is domain
# construction plus make_mesh_3. Mesh_3 runs under a timeout (its parallel mode with the
# manifold criterion can livelock). Certified: Delone exited 0 (closed 2-manifold, bounds met);
# Mesh_3's output checked with measure.quality (closed and manifold).
# Usage: bash bench/surface_closed_bench.sh [BUILD_DIR] [TIMEOUT_SECONDS]
set -uo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"; limit="${2:-120}"
cli="$build/bin/delone"; peer="$build/bin/delone_bench_surface_cgal"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
py() { /usr/bin/python3 -c "$@"; }
echo "| model | input triangles | Delone s | Delone vertices | Delone certified | Mesh_3 seq. s | vertices | closed manifold | speed-up | Mesh_3 par. s | vertices | closed manifold | speed-up |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for mesh in "$build"/testdata/data/meshes/*.off; do
  name="$(basename "$mesh" .off)"
  "$cli" info --json "$mesh" >"$tmp/i.json" 2>/dev/null || continue
  [ "$(py "import json; j=json.load(open('$tmp/i.json')); t=j.get('topology',{}); print(bool(t.get('closed') and t.get('manifold')))")" = True ] || continue
  "$cli" convert "$mesh" "$tmp/in.off" >/dev/null 2>&1 # triangulated, for CGAL's reader
  read -r diag tris < <(py "import json,math; j=json.load(open('$tmp/i.json')); b=j['bbox']; print(math.dist(b['min'], b['max']), j['quality']['triangles'])")
  size=$(py "print(0.01 * $diag)"); dist=$(py "print(0.001 * $diag)")
  if timeout -k 5 "$limit" "$cli" run surface.mesh -i "$mesh" -o "$tmp/d.off" --set angle=30 --set size=0.01 --set distance=0.001 \
      --set hausdorff_samples=0 --set allow_partial=true --report "$tmp/d.json" --progress none >/dev/null 2>&1; then
    read -r dt dv dc < <(py "import json; j=json.load(open('$tmp/d.json')); print(round(j['timings']['total'], 3), j['surface']['vertices'], j['surface']['guarantees_hold'])")
    # Mesh_3 gets Delone's own bounds in model units: its diagonal is the surface's, without
    # unused vertices (prim.off lists three that no face uses, doubling the file's diagonal).
    read -r size dist < <(py "import json; s=json.load(open('$tmp/d.json'))['surface']; print(s['size_bound'], s['distance_bound'])")
  else dt="timeout" dv="-" dc="False"; fi
  peer_row() { # mode -> "seconds | vertices | closed manifold"
    local out
    if out=$(timeout -k 5 "$limit" "$peer" "$tmp/in.off" 30 "$size" "$dist" "$tmp/c.off" "$1" 2>/dev/null); then
      "$cli" run measure.quality -i "$tmp/c.off" --report "$tmp/q.json" >/dev/null 2>&1
      py "import json,sys; o=json.loads(sys.argv[1]); q=json.load(open('$tmp/q.json')); t=q['topology']; print(o['seconds'], '|', o['vertices'], '|', t['closed'] and t['manifold'])" "$out"
    else echo "timeout | - | -"; fi
  }
  seq=$(peer_row sequential); par=$(peer_row parallel)
  ratio() { py "import sys; a=sys.argv[1].split('|')[0].strip(); print(round(float(a) / $dt, 2) if a != 'timeout' and '$dt' != 'timeout' else '-')" "$1"; }
  echo "| $name | $tris | $dt | $dv | $dc | $seq | $(ratio "$seq")x | $par | $(ratio "$par")x |"
done | tee "$tmp/table"
py "
import statistics
rows=[l.split('|') for l in open('$tmp/table') if l.startswith('| ') and not l.startswith('| model')]
def col(i): return [r[i].strip() for r in rows]
seq=[float(x[:-1]) for x in col(9) if x != '-x']; par=[float(x[:-1]) for x in col(13) if x != '-x']
print()
print('models: %d; Delone certified %d; Mesh_3 sequential timeouts %d, parallel timeouts %d' % (len(rows), col(5).count('True'), col(6).count('timeout'), col(10).count('timeout')))
print('speed-up over sequential Mesh_3: median %.2fx, lowest %.2fx (%s); over parallel: median %.2fx, lowest %.2fx' % (statistics.median(seq), min(seq), rows[[float(x[:-1]) if x!='-x' else 1e9 for x in col(9)].index(min(seq))][1].strip(), statistics.median(par), min(par)))
"
