#!/usr/bin/env bash
# Normal estimation, Delone against CGAL (pca, jet, vcm + mst_orient_normals) and Open3D
# (estimate_normals + orient_normals_consistent_tangent_plane) on identical point files
# sampled from armadillo with reference normals, at each noise level and, at 0.1% noise, with
# 5% outliers too. Prints one JSON line per run.
# Usage: bash bench/normals_bench.sh [BUILD_DIR] [SIZES] [NOISES] [VCM_SIZES]
# (CGAL's VCM runs only at the sizes in VCM_SIZES, default 100000: about 80 s per million.)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
sizes="${2:-100000 1000000}"
noises="${3:-0 0.001 0.005}"
vcm_sizes="${4:-100000}"
mesh="$build/testdata/data/meshes/armadillo.off"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
delone_run() { # file method k [more --set] -> JSON line with the engine's stage timings (I/O excluded)
  # method "default" sets nothing: the defaults (adaptive neighbourhoods) as a user gets them.
  local set=(--set method="$2" --set k="$3")
  [ "$2" = default ] && set=()
  "$build/bin/delone" run normals.estimate -i "$1" -o "$tmp/out.xyz" "${set[@]}" "${@:4}" \
    --report "$tmp/r.json" --progress none
  /usr/bin/python3 - "$tmp/r.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); n = r["normals"]; t = r["timings"]; ref = n["reference"]
print(json.dumps({"peer": "Delone " + n["method"], "points": n["points"], "k": n.get("adaptive", {}).get("k", n["k"]),
  "estimate_s": round(t.get("neighbours", 0) + t["estimate"], 3), "orient_s": round(t["orient"], 3),
  "unoriented": n["unoriented"], "mean_error_degrees": round(ref["mean_error_degrees"], 2),
  "p90_error_degrees": round(ref["p90_error_degrees"], 2), "oriented_like_reference": round(ref["oriented_like_reference"], 4)}))
PY
}
cases() { # noise outliers, one case per line
  for noise in $noises; do echo "$noise 0"; done
  case " $noises " in *" 0.001 "*) echo "0.001 0.05" ;; esac
}
for n in $sizes; do
  cases | while read -r noise outliers; do
    f="$tmp/armadillo_${n}_${noise}_${outliers}.xyz"
    "$build/bin/delone_bench_make_points" "$mesh" "$n" "$noise" "$outliers" "$f" >/dev/null
    echo "# armadillo, $n points, noise $noise of the diagonal, outliers $outliers"
    delone_run "$f" default 0 | sed 's/"Delone adaptive"/"Delone default (adaptive)"/'
    delone_run "$f" pca 18
    delone_run "$f" jet 18
    delone_run "$f" robust 18
    delone_run "$f" pca 48
    delone_run "$f" robust 48
    # VCM at CGAL's radii (offset 3, convolution 2 average spacings), then with the distance
    # to the measure of the 12 nearest; 18 neighbours for the MST orientation on every side.
    delone_run "$f" vcm 18
    delone_run "$f" vcm 18 --set dtm_k=12 | sed 's/"Delone vcm"/"Delone vcm, dtm_k = 12"/'
    "$build/bin/delone_bench_normals_cgal" "$f" pca 18
    "$build/bin/delone_bench_normals_cgal" "$f" jet 18
    case " $vcm_sizes " in
      # The radius overload (the one taking a neighbour count is broken in CGAL 5.5).
      *" $n "*) "$build/bin/delone_bench_normals_cgal" "$f" vcm 18 2>/dev/null ;;
    esac
    /usr/bin/python3 "$here/bench/normals_peer_open3d.py" "$f" 18 2>/dev/null | grep peer
  done
done
