#!/usr/bin/env bash
# surface.mesh on every closed 2-manifold mesh of CGAL's demo data at angle 30, size 0.01 and
# distance 0.001 (relative to the diagonal), two at a time (issue 18). Each run must either be
# certified, its output checked independently (welded again by mesh.repair: closed, no
# non-manifold edge, no pinched vertex split; measure.quality: every angle at least 30 degrees
# (to float32 rounding),
# no facet exempt), or be refused (exit 4 with a message and no output). FEATURE_ANGLE (default
# 0) protects the creases as surface.mesh's feature_angle does. Fails on anything else, and when fewer than FLOOR meshes are
# certified (the count this code reached; raise it as it improves).
# Usage: surface_closed_sweep.sh DELONE_CLI DATA_DIR [FLOOR]
set -uo pipefail
cli="$1"; data="$2"; floor="${3:-84}"; work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
json() { /usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }
one() {
  local file="$1" name; name="$(basename "$file")"; local d="$work/$name"; mkdir -p "$d"
  "$cli" info --json "$file" >"$d/in.json" 2>/dev/null || return 0
  [ "$(json "$d/in.json" "j.get('topology',{}).get('closed') and j['topology'].get('manifold')")" = True ] || return 0
  local genus; genus="$(json "$d/in.json" "j['topology']['genus']")"
  timeout -k 5 300 "$cli" run surface.mesh -i "$file" -o "$d/out.glb" --set angle=30 --set size=0.01 \
    --set distance=0.001 --set feature_angle="${FEATURE_ANGLE:-0}" --set hausdorff_samples=0 --progress none --report "$d/r.json" >/dev/null 2>"$d/err"
  local rc=$?
  if [ $rc -eq 4 ] && grep -q 'delone: error: surface.mesh' "$d/err" && [ ! -e "$d/out.glb" ]; then
    echo "refused $name: $(grep -m1 'delone: error' "$d/err" | cut -c1-160)"; return 0
  fi
  if [ $rc -ne 0 ]; then echo "FAIL $name: exit $rc $(tail -c 200 "$d/err")"; return 0; fi
  "$cli" run mesh.repair -i "$d/out.glb" -o "$d/w.glb" --set seams=merge --progress none --report "$d/w.json" >/dev/null 2>&1
  "$cli" run measure.quality -i "$d/out.glb" --report "$d/q.json" >/dev/null 2>&1
  local shape angle out_genus
  shape="$(json "$d/w.json" "j['repair']['topology']['closed'] and j['repair']['topology']['manifold'] and j['repair']['non_manifold_edges_cut']==0 and j['repair']['split_vertices']==0" 2>/dev/null)"
  angle="$(json "$d/q.json" "j['quality']['min_angle']" 2>/dev/null)"
  out_genus="$(json "$d/w.json" "j['repair']['topology']['genus']" 2>/dev/null)"
  if [ "$shape" != True ]; then echo "FAIL $name: exit 0 but the output is not a closed 2-manifold"; return 0; fi
  # 1e-3 degrees: glTF stores positions as float32, which moves the angles of small facets.
  if [ "$(/usr/bin/python3 -c "print($angle >= 30 - 1e-3)")" != True ]; then
    echo "FAIL $name: certified with a minimum angle of $angle"; return 0
  fi
  echo "certified $name: genus $genus -> $out_genus, min angle $angle"
}
export -f one json; export cli work FEATURE_ANGLE
find "$data/meshes" -maxdepth 1 -name '*.off' | sort | xargs -P 2 -I{} bash -c 'one "$@"' _ {} >"$work/log" 2>&1
sort "$work/log"
certified=$(grep -c '^certified' "$work/log"); refused=$(grep -c '^refused' "$work/log"); failed=$(grep -c '^FAIL' "$work/log")
kept=$(grep '^certified' "$work/log" | /usr/bin/python3 -c "import sys,re; print(sum(1 for l in sys.stdin if len(set(re.search(r'genus (\S+) -> (\S+),', l).groups())) == 1))")
echo "closed meshes: $((certified + refused + failed)); certified $certified (input genus kept $kept), refused $refused, failed $failed (floor $floor)"
[ "$failed" -eq 0 ] && [ "$certified" -ge "$floor" ]
