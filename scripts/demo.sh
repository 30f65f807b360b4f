#!/usr/bin/env bash
# The main job on the bundled input: install, build, then convert a real mesh (CGAL's
# elephant) to glTF and measure it: quality, topology and the Hausdorff distance between the
# original and its glTF copy. Outputs land in out/.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
"$here/scripts/install-deps.sh"
"$here/scripts/build.sh"
delone="$here/build/bin/delone"
input="${1:-$here/examples/elephant.off}"
mkdir -p "$here/out"
echo "== delone info $input"
"$delone" info "$input"
echo "== delone convert -> out/elephant.glb"
"$delone" convert "$input" "$here/out/elephant.glb"
echo "== delone run measure.quality (report: out/quality.json)"
"$delone" run measure.quality -i "$here/out/elephant.glb" --report "$here/out/quality.json"
cat "$here/out/quality.json"
echo "== delone run measure.hausdorff (original vs glTF copy; report: out/hausdorff.json)"
"$delone" run measure.hausdorff -i "$input" -i "$here/out/elephant.glb" --report "$here/out/hausdorff.json"
cat "$here/out/hausdorff.json"
