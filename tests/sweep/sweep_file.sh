#!/usr/bin/env bash
# One real file through info, convert, mesh.repair and every geometry operation with its
# defaults. Prints one line per step: "ok STEP FILE", "refused STEP FILE: message" or
# "FAIL STEP FILE: why". A failure is a crash, a hang (past the timeout), an exit 1 (internal
# error), a refusal without a message, or an exit 0 whose output an independent check rejects.
set -u
cli="$1"; file="$2"; work="$3"; limit="${SWEEP_TIMEOUT:-120}"
name="$(echo "$file" | tr '/ ' '__')"
dir="$work/$name"; mkdir -p "$dir"
fail() { echo "FAIL $1 $file: $2"; }
# Runs a step; sets rc and err. Exit codes 2-6 are refusals that must name the problem.
step() {
  local what="$1"; shift
  timeout -k 5 "$limit" "$@" >"$dir/out" 2>"$dir/err"; rc=$?
  err="$(grep -m1 'delone: error:' "$dir/err" | cut -c1-300)"
  if [ $rc -eq 0 ]; then return 0; fi
  if [ $rc -eq 124 ] || [ $rc -eq 137 ]; then fail "$what" "no answer within ${limit}s"; return 1; fi
  if [ $rc -ge 128 ] || [ $rc -eq 1 ]; then fail "$what" "exit $rc $(tail -c 300 "$dir/err")"; return 1; fi
  if [ -z "$err" ]; then fail "$what" "exit $rc without a message"; return 1; fi
  echo "refused $what $file: $err"; return 1
}
# An output of a refused or failed run must not exist.
no_output() { if [ -e "$1" ]; then fail "$2" "a failed run left $1"; fi; }
json() { /usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }

step info "$cli" info --json "$file" || exit 0
cp "$dir/out" "$dir/info.json"
kind="$(json "$dir/info.json" "j['kind']")"
echo "ok info $file"
if step convert "$cli" convert "$file" "$dir/c.ply"; then echo "ok convert $file"; else no_output "$dir/c.ply" convert; fi
if step convert_glb "$cli" convert "$file" "$dir/c.glb"; then echo "ok convert_glb $file"; else no_output "$dir/c.glb" convert_glb; fi

if [ "$kind" = "point set" ]; then
  if step normals "$cli" run normals.estimate -i "$file" -o "$dir/n.ply" --progress none; then
    "$cli" info --json "$dir/n.ply" >"$dir/ni.json" 2>/dev/null && \
      [ "$(json "$dir/ni.json" "any(a['name']=='NORMAL' for a in j['attributes'])")" = True ] \
      && echo "ok normals $file" || fail normals "the output has no normals"
  else no_output "$dir/n.ply" normals; fi
  exit 0
fi

# Repair: the welded result must be a consistently oriented 2-manifold.
if step repair "$cli" run mesh.repair -i "$file" -o "$dir/r.glb" --progress none --report "$dir/r.json"; then
  [ "$(json "$dir/r.json" "j['repair']['topology']['manifold'] and j['repair']['topology']['consistently_oriented']")" = True ] \
    && echo "ok repair $file" || fail repair "the repaired mesh is not an oriented 2-manifold"
  "$cli" info --json "$dir/r.glb" >"$dir/ri.json" 2>/dev/null && \
    [ "$(json "$dir/ri.json" "j['topology']['manifold']")" = True ] || fail repair "info finds the output non-manifold"
else no_output "$dir/r.glb" repair; fi

for op in remesh.enet surface.mesh normals.estimate; do
  out="$dir/$op.glb"
  if step "$op" "$cli" run "$op" -i "$file" -o "$out" --progress none --report "$dir/$op.json"; then
    "$cli" info --json "$out" >"$dir/oi.json" 2>"$dir/oerr" || { fail "$op" "its output cannot be read: $(cat "$dir/oerr")"; continue; }
    case "$op" in
      remesh.enet)
        # Independently: the output is a 2-manifold with the input's components and boundary
        # loops (welded again by position first where carried UVs split its seams), and the
        # report says every guarantee held.
        target="$dir/oi.json"; key="j['topology']"
        # Welding by position recovers the output's connectivity only where the input's parts
        # do not touch (mesh.repair split nothing); elsewhere the index-level checks stand alone.
        touching="$(json "$dir/r.json" "j['repair']['split_vertices'] + j['repair']['non_manifold_edges_cut'] > 0" 2>/dev/null || echo True)"
        if [ "$(json "$dir/$op.json" "j['remesh']['attributes']['seam_vertices']")" != 0 ] && [ "$touching" = True ]; then
          target="$dir/$op.json"; key="j['remesh']['topology_after']"
        elif [ "$(json "$dir/$op.json" "j['remesh']['attributes']['seam_vertices']")" != 0 ]; then
          "$cli" run mesh.repair -i "$out" -o "$dir/w.glb" --set seams=merge --progress none --report "$dir/w.json" >/dev/null 2>&1
          target="$dir/w.json"; key="j['repair']['topology']"
        fi
        [ "$(json "$dir/oi.json" "j['topology']['manifold']")" = True ] \
          && [ "$(json "$dir/$op.json" "j['remesh']['guarantees_hold']")" = True ] \
          && [ "$(json "$target" "($key['components'], $key['boundary_loops'])")" = "$(json "$dir/$op.json" "(j['remesh']['topology_before']['components'], j['remesh']['topology_before']['boundary_loops'])")" ] \
          && echo "ok $op $file" || fail "$op" "exit 0 but the output is not the 2-manifold of the input's topology it reports";;
      surface.mesh)
        # Seams split by carried UVs open the indices only: welded, it must be closed, or for an
        # open input have as many boundary loops as the input.
        loops="$(json "$dir/$op.json" "j['surface'].get('input_boundary_loops', 0)")"
        "$cli" run mesh.repair -i "$out" -o "$dir/w.glb" --set seams=merge --progress none --report "$dir/w.json" >/dev/null 2>&1 \
          && [ "$(json "$dir/w.json" "j['repair']['topology']['manifold'] and j['repair']['topology']['boundary_loops']==$loops and j['repair']['non_manifold_edges_cut']==0 and j['repair']['split_vertices']==0")" = True ] \
          && [ "$(json "$dir/$op.json" "j['surface']['guarantees_hold']")" = True ] \
          && echo "ok $op $file" || fail "$op" "exit 0 but the output is not a 2-manifold with the input's boundary loops";;
      normals.estimate)
        [ "$(json "$dir/oi.json" "any(a['name']=='NORMAL' for a in j['attributes'])")" = True ] \
          && echo "ok $op $file" || fail "$op" "the output has no normals";;
    esac
  else no_output "$out" "$op"; fi
done
rm -rf "$dir"
