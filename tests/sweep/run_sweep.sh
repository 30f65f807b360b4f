#!/usr/bin/env bash
# Every readable mesh and point set in assimp's test models and CGAL's demo data through
# info, convert, mesh.repair and every geometry operation with its defaults (sweep_file.sh),
# two files at a time. Fails on any crash, hang, unnamed refusal or uncertified exit 0.
set -euo pipefail
cli="$1"; data="$2"; work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
here="$(cd "$(dirname "$0")" && pwd)"
{ find /usr/share/assimp/models "$data" -type f \( -iname '*.gltf' -o -iname '*.glb' -o -iname '*.obj' \
    -o -iname '*.ply' -o -iname '*.off' -o -iname '*.stl' -o -iname '*.xyz' \) | sort; } >"$work/files"
xargs -P "$(nproc)" -I{} bash "$here/sweep_file.sh" "$cli" {} "$work" <"$work/files" >"$work/log" 2>&1 || true
sort "$work/log" >"$work/sorted"
grep '^FAIL' "$work/sorted" || true
echo "files: $(wc -l <"$work/files"); steps ok: $(grep -c '^ok' "$work/sorted" || true); refused with a message: $(grep -c '^refused' "$work/sorted" || true)"
for op in info convert repair remesh.enet surface.mesh normals.estimate normals; do
  echo "  $op: $(grep -c "^ok $op " "$work/sorted" || true) ok, $(grep -c "^refused $op " "$work/sorted" || true) refused, $(grep -c "^FAIL $op " "$work/sorted" || true) failed"
done
if [ -n "${SWEEP_LOG:-}" ]; then cp "$work/sorted" "$SWEEP_LOG"; fi
failed=$(grep -c '^FAIL' "$work/sorted" || true)
passed=$(grep -c '^ok\|^refused' "$work/sorted" || true)
echo "sweep: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
