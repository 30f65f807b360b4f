#!/usr/bin/env bash
# The main job on the bundled input: install, build, then remesh a real mesh (CGAL's
# elephant) into an epsilon-net of 2000 vertices under the root-curvature metric and print the
# report: covering and packing radii, Hausdorff distance to the input, topology before and
# after, angles, time per stage. Outputs land in out/.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
"$here/scripts/install-deps.sh"
"$here/scripts/build.sh"
delone="$here/build/bin/delone"
input="${1:-$here/examples/elephant.off}"
mkdir -p "$here/out"
echo "== delone info $input"
"$delone" info "$input"
echo "== delone run remesh.enet --set metric=curvature --set vertices=2000 -> out/elephant_enet.glb"
"$delone" run remesh.enet -i "$input" -o "$here/out/elephant_enet.glb" --set metric=curvature --set vertices=2000 \
  --report "$here/out/remesh.json"
cat "$here/out/remesh.json"
echo
echo "== delone run measure.quality on the result (report: out/quality.json)"
"$delone" run measure.quality -i "$here/out/elephant_enet.glb" --report "$here/out/quality.json"
cat "$here/out/quality.json"
echo
