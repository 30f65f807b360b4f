#!/usr/bin/env bash
# Digests of every operation's output and report (timings left out) on the benchmark meshes
# (armadillo, fandisk, elephant): run it before and after a change that should not change the
# algorithm, and compare the two lists (`diff before.md5 after.md5`).
#   scripts/output-digest.sh OUTDIR [CLI] [MESHES]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
out="$1"
cli="${2:-$here/build/bin/delone}"
meshes="${3:-$here/build/testdata/data/meshes}"
mkdir -p "$out"
run() { # op mesh suffix [more inputs]
  local op="$1" m="$2" tag="$3"
  shift 3
  "$cli" run "$op" -i "$meshes/$m.off" "$@" -o "$out/$m.$tag.glb" --progress none --report "$out/$m.$tag.json" \
    >/dev/null 2>&1 || echo "$op on $m failed" >&2
}
for m in armadillo fandisk elephant; do
  run remesh.enet "$m" enet
  run surface.mesh "$m" surface
  run voronoi.diagram "$m" voronoi
  run normals.estimate "$m" normals
  run mesh.repair "$m" repair
  "$cli" run measure.hausdorff -i "$meshes/$m.off" -i "$out/$m.enet.glb" --progress none \
    --report "$out/$m.hausdorff.json" >/dev/null 2>&1 || echo "measure.hausdorff on $m failed" >&2
done
python3 - "$out" <<'PY'
import glob, hashlib, json, os, sys
def strip(x):
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items() if "time" not in k and "seconds" not in k and k != "timings"}
    if isinstance(x, list):
        return [strip(v) for v in x]
    return x
out = sys.argv[1]
for f in sorted(glob.glob(f"{out}/*.glb")):
    print(hashlib.md5(open(f, "rb").read()).hexdigest(), os.path.basename(f))
for f in sorted(glob.glob(f"{out}/*.json")):
    text = json.dumps(strip(json.load(open(f))), sort_keys=True).encode()
    print(hashlib.md5(text).hexdigest(), os.path.basename(f), "(report, timings left out)")
PY
