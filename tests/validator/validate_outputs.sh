#!/usr/bin/env bash
# Writes .glb, .gltf (external buffer) and .gltf (embedded) from real meshes, point sets and
# glTF samples through the CLI, and runs the Khronos validator on each: 0 errors, 0 warnings.
set -euo pipefail
cli="$1" meshes="$2" validator="$3" assimp="$4"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
[ -d "$validator/node_modules/gltf-validator" ] || (cd "$validator" && npm install --no-audit --no-fund --silent)
files=()
for m in armadillo fandisk elephant; do
  "$cli" convert "$meshes/$m.off" "$out/$m.glb" >/dev/null
  "$cli" convert "$meshes/$m.off" "$out/$m.gltf" >/dev/null
  "$cli" convert "$meshes/$m.off" "$out/${m}_embedded.gltf" --embed >/dev/null
  files+=("$out/$m.glb" "$out/$m.gltf" "$out/${m}_embedded.gltf")
done
# A point set, and meshes with normals, texture coordinates and colours from glTF samples.
if ls "$meshes"/../points_3/*.xyz >/dev/null 2>&1; then
  first=$(ls "$meshes"/../points_3/*.xyz | head -1)
  "$cli" convert "$first" "$out/points.glb" >/dev/null && files+=("$out/points.glb")
fi
for s in "BoxTextured-glTF-Binary/BoxTextured.glb" "2CylinderEngine-glTF-Binary/2CylinderEngine.glb" \
         "BoxTexcoords-glTF/boxTexcoords.gltf"; do
  name=$(basename "$s" | sed 's/\.[a-z]*$//')
  "$cli" convert "$assimp/$s" "$out/$name.glb" >/dev/null
  files+=("$out/$name.glb")
done
# Normals estimated on a point set and on a mesh, written as glTF POINTS and TRIANGLES.
"$cli" run normals.estimate -i "$meshes/../points_3/kitten.xyz" -o "$out/kitten_normals.glb" --set method=pca --progress none >/dev/null
"$cli" run normals.estimate -i "$meshes/fandisk.off" -o "$out/fandisk_normals.gltf" --set feature_angle=40 --progress none >/dev/null
files+=("$out/kitten_normals.glb" "$out/fandisk_normals.gltf")
# A remeshed surface with its per-vertex _EPSILON attribute.
"$cli" run remesh.enet -i "$meshes/elephant.off" -o "$out/elephant_enet.glb" --set vertices=800 --set hausdorff_samples=0 --progress none >/dev/null
"$cli" run remesh.enet -i "$meshes/fandisk.off" -o "$out/fandisk_enet.gltf" --set vertices=800 --set hausdorff_samples=0 --progress none >/dev/null
files+=("$out/elephant_enet.glb" "$out/fandisk_enet.gltf")
# Surface meshes by restricted Delaunay refinement: of a mesh, of the trefoil tube, of an expression.
"$cli" run surface.mesh -i "$meshes/elephant.off" -o "$out/elephant_rdt.glb" --progress none >/dev/null
"$cli" run surface.mesh -o "$out/trefoil.gltf" --set domain=implicit --set surface=trefoil --progress none >/dev/null
"$cli" run surface.mesh -o "$out/quartic.glb" --set domain=implicit --set 'expression=x^4 + y^4 + z^4 - 1' --progress none >/dev/null
files+=("$out/elephant_rdt.glb" "$out/trefoil.gltf" "$out/quartic.glb")
# mesh.repair's output (seams split, every attribute kept) and a textured box remeshed with its UVs.
"$cli" run mesh.repair -i "$assimp/2CylinderEngine-glTF-Binary/2CylinderEngine.glb" -o "$out/engine_repaired.glb" --progress none >/dev/null
"$cli" run remesh.enet -i "$assimp/BoxTextured-glTF-Binary/BoxTextured.glb" -o "$out/box_enet.gltf" --set vertices=800 --progress none >/dev/null
files+=("$out/engine_repaired.glb" "$out/box_enet.gltf")
node "$validator/validate.mjs" "${files[@]}"
echo "gltf.khronos_validator: ${#files[@]} files, 0 errors, 0 warnings"
