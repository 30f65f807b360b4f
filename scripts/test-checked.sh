#!/usr/bin/env bash
# Runs the checked build's tests (build it first with scripts/build-checked.sh): the unit tier
# and the unit tests of plugins/common and the engine, the ABI tests but the long end-to-end suites (at
# -O0 under the sanitizers those take tens of minutes; the Release build runs them), every
# geometry operation once on a small mesh (their invariant checks on). Any sanitizer report, failed
# assertion or broken invariant fails it.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build-checked}"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export LSAN_OPTIONS="suppressions=$here/tests/sanitizers/lsan.supp"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# The slowest internal tests (over 10 s each here, checked) are left to the Release run.
slow_internal="EmbeddingFit.ACompleteElevenPointGraph*:EmbeddingFit.UniformLengths*:EnetRemesher.ReportedRadii*:EnetRemesher.FandiskKeepsItsCreases:*LimitSurface.ExactCurvature*:Curvature.Cylinder*:Curvature.Torus*:VertexFit.*"
fast_abi="MeshApi.*:AbiMisuse.*:Formats.*:AssimpWrongTypes.*:BadInput.*:Plugins.*:Parameters.*:Run.*:Measure.*:MeshDomainErrors.*:Expression.*:CgalMeshes/RoundTrip.*:Samples/*"
echo "== checked: the unit tier (tests/unit/common)"
"$build/bin/delone_unit_tests" --gtest_brief=1
echo "== checked: internal unit tests"
"$build/bin/delone_internal_tests" --gtest_filter="-$slow_internal" --gtest_brief=1
echo "== checked: ABI tests ($fast_abi)"
"$build/bin/delone_abi_tests" --gtest_filter="$fast_abi" --gtest_brief=1
echo "== checked: C99 host"
"$build/bin/delone_c99_test" "$build/testdata/data/meshes/fandisk.off"
echo "== checked: every geometry operation once on a small CGAL mesh"
meshes="$build/testdata/data/meshes"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
run() { # op args...
  "$build/bin/delone" run "$@" --report "$tmp/report.json" --progress none >/dev/null
  python3 -c "import json,sys; r=json.load(open(sys.argv[1])); sys.exit(r['status'] != 'ok')" "$tmp/report.json"
  echo "  $1 ok"
}
run remesh.enet -i "$meshes/fandisk.off" -o "$tmp/remeshed.glb" --set vertices=800
run surface.mesh -i "$meshes/knot1.off" -o "$tmp/surface.glb" --set size=0.03 --set distance=0.003
run voronoi.diagram -i "$meshes/elephant.off" -o "$tmp/cells.glb" --set site_count=60 --set metric=seg
run normals.estimate -i "$meshes/elephant.off" -o "$tmp/normals.ply"
run mesh.repair -i "$here/tests/data/bad/nonmanifold_edge_three_triangles.off" -o "$tmp/repaired.glb"
run measure.hausdorff -i "$meshes/fandisk.off" -i "$tmp/remeshed.glb" --set samples=20000
# The readers under the sanitizers are the fuzzers' (tests/fuzz, seeded with the bad corpus);
# READERS_ONLY=1 bash tests/sweep/bad_corpus.sh build-checked/bin/delone tests/data/bad runs the
# corpus through this CLI's convert and info as well (1.5 minutes).
