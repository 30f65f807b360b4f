#!/usr/bin/env bash
# Hausdorff error of remesh.enet (curvature metric) and of CGAL's Mesh_3 against the vertex
# count n on one mesh, n from 1k to 64k: a CSV and a log-log plot (PNG) with the fitted slopes.
# Paper 001 Theorem 4.2 predicts error ~ (total root curvature / n)^(2/d), slope -1 for
# surfaces (d = 2), drawn dotted from Delone's first point. Needs python3-matplotlib.
# Usage: [PLOT_ONLY=1] bash bench/remesh_convergence.sh [BUILD_DIR] [MESH] [OUT_PREFIX]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
mesh="${2:-$build/testdata/data/meshes/armadillo.off}"
out="${3:-$here/bench/remesh_convergence}"
counts="${COUNTS:-1000 2000 4000 8000 16000 32000 64000}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cli="$build/bin/delone"
hausdorff() {
  "$cli" run measure.hausdorff -i "$1" -i "$mesh" --set samples=400000 --report "$tmp/h.json" --progress none >/dev/null
  /usr/bin/python3 -c "import json; print(json.load(open('$tmp/h.json'))['hausdorff']['relative'])"
}
# PLOT_ONLY=1: only the plot again, from the CSV already there.
[ -n "${PLOT_ONLY:-}" ] && counts=""
[ -z "${PLOT_ONLY:-}" ] && echo "tool,n,vertices,seconds,hausdorff_relative" > "$out.csv"
for n in $counts; do
  "$cli" run remesh.enet -i "$mesh" -o "$tmp/d.off" --set vertices=$n --set hausdorff_samples=0 \
    --report "$tmp/d.json" --progress none >/dev/null
  read -r v t < <(/usr/bin/python3 -c "import json; r=json.load(open('$tmp/d.json')); print(r['remesh']['vertices'], r['timings']['total'])")
  echo "delone-curvature,$n,$v,$t,$(hausdorff "$tmp/d.off")" >> "$out.csv"
  peer=$("$build/bin/delone_bench_remesh_cgal" "$mesh" mesh3 "$n" "$tmp/p.off")
  read -r v t < <(/usr/bin/python3 -c "import json,sys; r=json.loads(sys.argv[1]); print(r['vertices'], r['seconds'])" "$peer")
  echo "cgal-mesh3,$n,$v,$t,$(hausdorff "$tmp/p.off")" >> "$out.csv"
  tail -2 "$out.csv"
done
/usr/bin/python3 - "$out.csv" "$out.png" <<'PY'
import csv, math, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
rows = list(csv.DictReader(open(sys.argv[1])))
fig, ax = plt.subplots(figsize=(6, 4.5))
for tool, style in (("delone-curvature", "o-"), ("cgal-mesh3", "s--")):
    pts = [(float(r["vertices"]), float(r["hausdorff_relative"])) for r in rows if r["tool"] == tool]
    if len(pts) < 2:
        continue
    xs, ys = [math.log(p[0]) for p in pts], [math.log(p[1]) for p in pts]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    ax.loglog([p[0] for p in pts], [p[1] for p in pts], style, label="%s (slope %.2f)" % (tool, slope))
    print("%s slope %.3f" % (tool, slope))
ref = sorted((float(r["vertices"]), float(r["hausdorff_relative"])) for r in rows if r["tool"] == "delone-curvature")
if ref:
    x0, y0 = ref[0]
    x1 = ref[-1][0]
    ax.loglog([x0, x1], [y0, y0 * x0 / x1], ":", color="gray", label="slope -1 (theory)")
ax.set_xlabel("vertices n")
ax.set_ylabel("Hausdorff distance / bounding-box diagonal")
ax.set_title("Error against vertex count (theory: slope -1)")
ax.grid(True, which="both", alpha=0.3)
ax.legend()
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=110)
PY
