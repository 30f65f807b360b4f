#!/usr/bin/env bash
# Runs tests/blender/test_addon.py in Debian's Blender, in background mode, with a private
# user configuration (so the add-on is installed from the zip like a user would).
set -euo pipefail
zip="$1" cli="$2" meshes="$3" test_plugins="$4"
here="$(cd "$(dirname "$0")" && pwd)"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
command -v blender >/dev/null || { echo "blender is not installed (apt-get install blender python3-numpy)"; exit 1; }
"$cli" convert "$meshes/armadillo.off" "$tmp/armadillo.ply" >/dev/null
# A textured glTF remeshed by the CLI, for Blender's own glTF importer.
"$cli" run remesh.enet -i /usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb \
  -o "$tmp/box_enet.glb" --set vertices=800 --progress none >/dev/null
export BLENDER_USER_CONFIG="$tmp/config" BLENDER_USER_SCRIPTS="$tmp/scripts"
mkdir -p "$BLENDER_USER_CONFIG" "$BLENDER_USER_SCRIPTS"
blender -b --factory-startup --python-exit-code 1 --python "$here/test_addon.py" -- \
  "$zip" "$tmp/armadillo.ply" "$test_plugins" "$tmp/box_enet.glb" 2>&1 | grep -v "^Warning: region type\|^Read prefs\|^Color management"
