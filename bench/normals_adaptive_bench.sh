#!/usr/bin/env bash
# The default normals (method adaptive) against every fixed k of PCA and the former default
# (robust, k = 17), per shape and noise level: 100k points sampled with their true normals
# (delone_bench_make_points), mean angular error in degrees. Shapes after the "|" were not
# looked at while the rule's constants were chosen.
# Usage: bash bench/normals_adaptive_bench.sh [BUILD_DIR] [POINTS]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
points="${2:-100000}"
tuned="armadillo elephant bull hand dino knot ellipsoid"
held_out="cow camel fandisk homer elk ChineseDragon-10kv"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
run() { # file [--set ...] -> "error k seconds"
  "$build/bin/delone" run normals.estimate -i "$1" -o "$tmp/out.xyz" "${@:2}" --report "$tmp/r.json" --progress none
  /usr/bin/python3 - "$tmp/r.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); n = r["normals"]; t = r["timings"]
k = n.get("adaptive", {}).get("k", n.get("k"))
print(f'{n["reference"]["mean_error_degrees"]:.2f} {k} {t.get("neighbours", 0) + t["estimate"] + t["orient"]:.2f}')
PY
}
fixed="6 10 15 25 40 64"
echo "| shape | noise | outliers | adaptive (k) | best fixed pca (k) | adaptive / best | robust k=17 | pca k=${fixed// /, k=} |"
echo "|---|---|---|---|---|---|---|---|"
for shape in $tuned "|" $held_out; do
  [ "$shape" = "|" ] && { echo "| *held out* | | | | | | | |"; continue; }
  for c in "0 0" "0.001 0" "0.005 0" "0.001 0.05"; do
    set -- $c
    f="$tmp/$shape.xyz"
    "$build/bin/delone_bench_make_points" "$build/testdata/data/meshes/$shape.off" "$points" "$1" "$2" "$f" >/dev/null
    read -r ae ak _ < <(run "$f")
    read -r re _ _ < <(run "$f" --set method=robust)
    best=999 bestk=0 row=""
    for k in $fixed; do
      read -r e _ _ < <(run "$f" --set method=pca --set k="$k")
      row="$row $e |"
      if python3 -c "import sys; sys.exit(0 if $e < $best else 1)"; then best=$e bestk=$k; fi
    done
    ratio=$(python3 -c "print(f'{$ae / $best:.3f}')")
    echo "| $shape | $1 | $2 | $ae ($ak) | $best ($bestk) | $ratio | $re |$row"
  done
done
