#!/usr/bin/env bash
# The delone CLI end to end: commands, exit codes, exact messages, atomic outputs, JSON
# progress lines and Ctrl-C. Each check prints what it tested; the first failure stops.
set -uo pipefail
cli="$1" meshes="$2" test_plugins="$3" validator="$4"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
passed=0
failed=0
fail() { echo "FAIL: $*"; failed=$((failed + 1)); }
ok() { passed=$((passed + 1)); }

# expect CODE "stderr substring" -- command...
expect() {
  local code="$1" msg="$2"
  shift 2
  "$@" >"$work/out" 2>"$work/err"
  local rc=$?
  if [ "$rc" -ne "$code" ]; then fail "$* exited $rc, expected $code; stderr: $(head -c 400 "$work/err")"; return; fi
  if [ -n "$msg" ] && ! grep -qF -- "$msg" "$work/err" "$work/out"; then
    fail "$*: output lacks '$msg'; got: $(head -c 400 "$work/err")"; return
  fi
  ok
}

arm="$meshes/armadillo.off"
fan="$meshes/fandisk.off"
misbehaving=(--plugin-dir "$test_plugins/misbehaving")

# Listing and help from the schemas.
expect 0 "measure.hausdorff" "$cli" ops
"$cli" ops --json >"$work/ops.json" && python3 -c "import json,sys; ops=json.load(open('$work/ops.json')); assert {'measure.hausdorff','measure.quality'} <= {o['id'] for o in ops}; assert all(o['schema']['type']=='object' for o in ops)" && ok || fail "ops --json"
expect 0 "samples (integer, range 0 .. 100000000, default 200000)" "$cli" help measure.hausdorff
expect 2 "unknown operation 'nope'" "$cli" help nope

# convert and info.
expect 0 "26002 vertices, 52000 triangles" "$cli" convert "$arm" "$work/arm.glb"
expect 0 "manifold, closed, 1 component(s), 0 boundary loop(s), genus 0" "$cli" info "$work/arm.glb"
"$cli" info --json "$fan" >"$work/info.json" && python3 -c "import json; j=json.load(open('$work/info.json')); assert j['triangles']==12946 and j['topology']['manifold']" && ok || fail "info --json"

# run: a report on stdout or in a file.
"$cli" run measure.hausdorff -i "$arm" -i "$work/arm.glb" --set samples=20000 >"$work/rep.json" 2>"$work/err" \
  && python3 -c "import json; j=json.load(open('$work/rep.json')); assert j['status']=='ok' and j['hausdorff']['max'] < 1e-5" && ok || fail "run hausdorff"
expect 0 "" "$cli" run measure.quality -i "$fan" --report "$work/q.json"
python3 -c "import json; j=json.load(open('$work/q.json')); assert j['topology']['genus']==0" && ok || fail "report file"

# Usage errors (exit 2) with the key named.
expect 2 "unknown parameter 'colour' for 'measure.quality' (known: none)" "$cli" run measure.quality -i "$fan" --set colour=red
expect 2 "parameter 'samples' of 'measure.hausdorff': expected an integer, got the string \"lots\"" \
  "$cli" run measure.hausdorff -i "$fan" -i "$fan" --set samples=lots
expect 2 "parameter 'samples' of 'measure.hausdorff': -5 is below the minimum 0" \
  "$cli" run measure.hausdorff -i "$fan" -i "$fan" --set samples=-5
expect 2 "--set 'samples': expected key=value" "$cli" run measure.hausdorff -i "$fan" --set samples
expect 2 "'measure.quality' takes 1 input(s) (-i), got 2" "$cli" run measure.quality -i "$fan" -i "$fan"
expect 2 "unknown operation 'remesh.bogus'" "$cli" run remesh.bogus -i "$fan"
expect 2 "" "$cli" frobnicate
expect 2 "--progress must be auto, bar, json or none, not 'loud'" "$cli" run measure.quality -i "$fan" --progress loud

# Bad input (exit 3).
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n' >"$work/bad.off"
expect 3 "line 6: face 0 refers to vertex 9, but there are 3 vertices" "$cli" info "$work/bad.off"
expect 3 "cannot open '$work/missing.off': no such file" "$cli" run measure.quality -i "$work/missing.off"
: >"$work/empty.glb"
expect 3 "is empty" "$cli" convert "$work/empty.glb" "$work/x.off"
expect 3 "unknown format 'dat'" "$cli" info "$work/mesh.dat"

# Outputs are atomic: a failed run leaves an existing output untouched and no temporary files.
cp "$work/arm.glb" "$work/keep.glb"
before=$(md5sum <"$work/keep.glb")
expect 130 "operation 'test.slow' was cancelled" bash -c "
  '$cli' ${misbehaving[*]} run test.slow -i '$fan' --set seconds=20 --report '$work/slow.json' &
  pid=\$!; sleep 1; kill -INT \$pid; wait \$pid"
python3 -c "import json; j=json.load(open('$work/slow.json')); assert j['status']=='cancelled'" && ok || fail "cancelled report"
expect 4 "test.fail could not do it" "$cli" "${misbehaving[@]}" run test.fail -i "$fan"
expect 1 "failed with an exception: boom" "$cli" "${misbehaving[@]}" run test.throw -i "$fan"
expect 5 "cannot write '/nonexistent-dir/out.glb" "$cli" "${misbehaving[@]}" run test.echo -i "$fan" --set mode=fast -o /nonexistent-dir/out.glb
[ "$(md5sum <"$work/keep.glb")" = "$before" ] && ok || fail "existing output changed"
leftovers=$(find "$work" -maxdepth 1 -name '*.tmp*')
[ -z "$leftovers" ] && ok || fail "temporary files left: $leftovers"

# A mesh-producing run, with JSON progress lines on stderr, and its glTF validated.
"$cli" "${misbehaving[@]}" run test.echo -i "$fan" --set mode=exact -o "$work/echo.glb" --progress=json \
  >"$work/echo.json" 2>"$work/progress.jsonl" && ok || fail "echo run"
python3 - "$work/progress.jsonl" <<'PY' && ok || fail "progress lines"
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
kinds = [l["type"] for l in lines]
assert "progress" in kinds and "log" in kinds and kinds[-1] == "done", kinds
assert lines[-1]["status"] == "ok"
assert all(0 <= l["fraction"] <= 1 for l in lines if l["type"] == "progress")
PY
node "$validator/validate.mjs" "$work/echo.glb" >/dev/null && ok || fail "validator on run output"
expect 2 "'test.echo' writes a mesh: give -o OUTPUT" "$cli" "${misbehaving[@]}" run test.echo -i "$fan" --set mode=fast
expect 2 "produces a report, not a mesh" "$cli" run measure.quality -i "$fan" -o "$work/q.glb"

# Plugins: a missing folder and a wrong-ABI plugin.
expect 6 "plugin path '/nonexistent/plugins' does not exist" "$cli" --plugin-dir /nonexistent/plugins ops
expect 6 "no operations: no plugin was loaded" "$cli" --no-default-plugins --plugin-dir "$test_plugins/wrong_abi" ops
grep -qF "was built for Delone ABI 2.3, but this engine implements ABI 1.1" "$work/err" && ok || fail "wrong ABI message: $(cat "$work/err")"

# DELONE_PLUGIN_PATH adds folders (colon-separated) to the default plugins.
DELONE_PLUGIN_PATH="/nonexistent:$test_plugins/misbehaving" "$cli" ops >"$work/ops.txt" 2>&1
grep -q "test.echo" "$work/ops.txt" && grep -q "measure.quality" "$work/ops.txt" && ok || fail "DELONE_PLUGIN_PATH: $(cat "$work/ops.txt")"

# The CLI re-executes itself with glibc's malloc.hugetlb tunable (huge pages for its heap):
# the output bytes are the same with it turned off, and a tunable the user set is kept.
"$cli" run remesh.enet -i "$fan" -o "$work/hp1.off" --set vertices=40 --progress none >/dev/null 2>&1
DELONE_NO_HUGE_PAGES=1 "$cli" run remesh.enet -i "$fan" -o "$work/hp0.off" --set vertices=40 --progress none >/dev/null 2>&1
[ -s "$work/hp1.off" ] && cmp -s "$work/hp1.off" "$work/hp0.off" && ok || fail "huge pages changed the output"
GLIBC_TUNABLES=glibc.malloc.check=0 "$cli" ops >/dev/null 2>&1 && ok || fail "with the user's GLIBC_TUNABLES"

echo "cli: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
