#!/usr/bin/env bash
# `delone batch` end to end: folders, patterns and manifests; jobs that fail, crash, hang or
# run out of memory failing alone; kill -9 of the whole batch leaving only complete outputs;
# --resume; shards and their merge; the Slurm recipe; progress lines; exact usage errors.
set -uo pipefail
cli="$(realpath "$1")" meshes="$(realpath "$2")" test_plugins="$(realpath "$3")"
work="$(mktemp -d)"
trap 'pkill -KILL -f "$work" 2>/dev/null; rm -rf "$work"' EXIT
passed=0
failed=0
fail() { echo "FAIL: $*"; failed=$((failed + 1)); }
ok() { passed=$((passed + 1)); }
faulty=(--plugin-dir "$test_plugins/faulty")

# expect CODE "substring of stdout+stderr" -- command...
expect() {
  local code="$1" msg="$2"
  shift 2
  "$@" >"$work/.stdout" 2>"$work/.stderr"
  local rc=$?
  if [ "$rc" -ne "$code" ]; then fail "$* exited $rc, expected $code; stderr: $(head -c 600 "$work/.stderr")"; return; fi
  if [ -n "$msg" ] && ! grep -qF -- "$msg" "$work/.stderr" "$work/.stdout"; then
    fail "$*: output lacks '$msg'; got: $(head -c 600 "$work/.stderr") $(head -c 600 "$work/.stdout")"; return
  fi
  ok
}

# Every mesh file in a folder is complete: it reads back, with the vertex and triangle
# counts its report names when it has one.
check_outputs() {
  python3 - "$cli" "$1" <<'PY' || return 1
import json, os, subprocess, sys
cli, folder = sys.argv[1], sys.argv[2]
bad = []
for name in sorted(os.listdir(folder)):
    path = os.path.join(folder, name)
    if not name.endswith(".glb"):
        continue
    r = subprocess.run([cli, "info", "--json", path], capture_output=True, text=True)
    if r.returncode != 0:
        bad.append(f"{name}: {r.stderr.strip()}")
        continue
    info = json.loads(r.stdout)
    if info["vertices"] == 0:
        bad.append(f"{name}: empty")
    report = path + ".report.json"
    if os.path.exists(report):
        expected = json.load(open(report))["output"]
        if (info["vertices"], info["triangles"]) != (expected["vertices"], expected["triangles"]):
            bad.append(f"{name}: {info['vertices']}/{info['triangles']}, its report says {expected}")
if bad:
    print("incomplete outputs:", bad)
    sys.exit(1)
PY
}

mkdir -p "$work/in/sub"
for m in fandisk elephant knot1 bunny00 cactus; do cp "$meshes/$m.off" "$work/in/"; done
cp "$meshes/sphere.off" "$work/in/sub/" 2>/dev/null || cp "$meshes/cube.off" "$work/in/sub/"
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n' >"$work/in/bad.off"
cd "$work" || exit 1

# 1. A folder through remesh.enet, two jobs at a time: the bad file fails alone (exit 4).
expect 4 "in/bad.off: off 'in/bad.off' line 6: face 0 refers to vertex 9, but there are 3 vertices  (no report)" \
  "$cli" batch in --op remesh.enet --set vertices=600 -o out/ -j 2 --summary s1.jsonl
python3 - <<'PY' && ok || fail "folder batch summary: $(cat s1.jsonl)"
import json
recs = [json.loads(l) for l in open("s1.jsonl")]
assert len(recs) == 6, len(recs)
by = {r["inputs"][0].split("/")[-1]: r for r in recs}
assert by["bad.off"]["status"] == "failed" and by["bad.off"]["failure"] == "exit" and by["bad.off"]["exit_code"] == 3
assert by["bad.off"]["reason"] == "off 'in/bad.off' line 6: face 0 refers to vertex 9, but there are 3 vertices", by["bad.off"]["reason"]
for n in ["fandisk.off", "elephant.off", "knot1.off", "bunny00.off", "cactus.off"]:
    r = by[n]
    assert r["status"] == "ok", r
    rep = json.load(open(r["report"]))
    assert rep["status"] == "ok" and abs(rep["output"]["vertices"] - 600) <= 6, rep["output"]
assert [r["index"] for r in recs] == list(range(6))
PY
check_outputs out && ok || fail "outputs of the folder batch"
[ ! -e out/bad.glb ] && ok || fail "a failed job left an output"
grep -q "delone: batch: 5 ok, 0 skipped (complete), 1 failed of 6; summary in s1.jsonl" "$work/.stderr" && ok || fail "batch total line: $(tail -1 "$work/.stderr")"

# 2. --resume skips complete outputs; a touched input is redone.
sleep 1.1
touch in/knot1.off
expect 4 "" "$cli" batch in --op remesh.enet --set vertices=600 -o out/ -j 2 --resume --summary s2.jsonl
python3 -c "
import json
recs = {r['inputs'][0].split('/')[-1]: r['status'] for r in map(json.loads, open('s2.jsonl'))}
assert recs == {'bad.off': 'failed', 'bunny00.off': 'skipped', 'cactus.off': 'skipped', 'elephant.off': 'skipped', 'fandisk.off': 'skipped', 'knot1.off': 'ok'}, recs
" && ok || fail "resume: $(cat s2.jsonl)"

# 3. A recursive folder keeps its tree in {rel}; a quoted pattern; a report-only operation.
expect 4 "6 ok, 0 skipped (complete), 1 failed of 7" "$cli" batch in -r --op measure.quality -o 'q/{rel}.json' --summary s3.jsonl
[ -f "q/sub/$(basename "$(ls in/sub/*)" .off).json" ] && ok || fail "recursive {rel}: $(find q)"
expect 4 "" "$cli" batch 'in/*.off' --op measure.quality -o 'q2/{stem}-{index}.json' --summary s4.jsonl
python3 -c "
import json
recs = list(map(json.loads, open('s4.jsonl')))
assert len(recs) == 6 and sum(r['status'] == 'ok' for r in recs) == 5
for r in recs:
    if r['status'] == 'ok':
        assert json.load(open(r['report']))['topology']['manifold'] is not None and r['output'] == ''
" && ok || fail "pattern batch: $(cat s4.jsonl)"

# 4. A faulty plugin: a crash, a hang, a memory hog each fail alone with their own reason.
cat >faulty.jsonl <<J
{"input": "$meshes/fandisk.off", "output": "f/repaired.glb", "op": "mesh.repair"}
{"input": "$meshes/fandisk.off", "output": "f/crash.glb", "op": "faulty.crash"}
{"input": "$meshes/fandisk.off", "output": "f/hog.glb", "op": "faulty.hog"}
# a comment line, then a report-only job
{"input": ["$meshes/fandisk.off", "$meshes/fandisk.off"], "output": "f/h.json", "op": "measure.hausdorff", "params": {"samples": 1000}}
J
echo "{\"input\": \"$meshes/fandisk.off\", \"output\": \"f/hang.glb\", \"op\": \"faulty.hang\"}" >hang.jsonl
expect 4 "" "$cli" "${faulty[@]}" batch --manifest faulty.jsonl -j 2 --timeout 120 --memory 1G --summary s5.jsonl
expect 4 "" "$cli" "${faulty[@]}" batch --manifest hang.jsonl --timeout 2 --summary s5h.jsonl
cat s5h.jsonl >>s5.jsonl
python3 - <<'PY' && ok || fail "faulty jobs: $(cat s5.jsonl)"
import json, os
r = {x["op"]: x for x in map(json.loads, open("s5.jsonl"))}
assert r["mesh.repair"]["status"] == "ok" and os.path.exists("f/repaired.glb")
c = r["faulty.crash"]
assert c["failure"] == "signal" and c["signal"] == 11 and c["reason"].startswith("crashed with signal 11 (Segmentation fault) in stage 'about to crash'"), c
assert c["report"] is None and not os.path.exists("f/crash.glb")
h = r["faulty.hang"]
assert h["failure"] == "timeout" and h["reason"] == "timed out after 2.0 s in stage 'hanging' (killed: it did not stop when cancelled)", h
assert 2.0 <= h["seconds"] < 15, h["seconds"]
m = r["faulty.hog"]
assert m["failure"] == "memory" and m["reason"] == "operation 'faulty.hog' (plugin 'faulty') ran out of memory (the job's limit: 1024 MB)", m
assert m["peak_rss_mb"] < 1024
assert r["measure.hausdorff"]["status"] == "ok" and json.load(open("f/h.json"))["hausdorff"]["max"] < 1e-6
PY
leftover=$(pgrep -f "faulty.hang" | wc -l)
[ "$leftover" -eq 0 ] && ok || fail "a hung job is still running"

# 5. kill -9 of the whole batch, three times at different moments: every output present is
#    complete, no job outlives the batch; then --resume finishes the rest, skipping the done.
printf '' >slow.jsonl
for i in $(seq 0 11); do
  echo "{\"input\": \"$meshes/armadillo.off\", \"output\": \"k/a$i.glb\", \"op\": \"faulty.slow_copy\", \"params\": {\"seconds\": 0.4}}" >>slow.jsonl
done
for t in 0.7 1.3 0.9; do
  "$cli" "${faulty[@]}" batch --manifest slow.jsonl -j 2 --resume --summary sk.jsonl >/dev/null 2>&1 &
  pid=$!
  sleep "$t"
  kill -9 "$pid"
  wait "$pid" 2>/dev/null
  sleep 0.3
  [ "$(pgrep -f "slow.jsonl" | wc -l)" -eq 0 ] && ok || fail "jobs outlived a killed batch"
  mkdir -p k
  check_outputs k && ok || fail "kill -9 at $t s left a partial output"
done
done_before=$(ls k/*.glb 2>/dev/null | wc -l)
expect 0 "delone: batch: $((12 - done_before)) ok, $done_before skipped (complete), 0 failed of 12" \
  "$cli" "${faulty[@]}" batch --manifest slow.jsonl -j 2 --resume --summary sk.jsonl
[ "$(ls k/*.glb | wc -l)" -eq 12 ] && [ -z "$(find k -name '*.tmp*')" ] && ok || fail "resume after kill -9: $(ls k)"
check_outputs k && ok || fail "outputs after resume"

# 6. Shards split the list deterministically and disjointly; merge joins them.
for i in 0 1 2; do
  "$cli" batch in --op measure.quality -o 'sh/{stem}.json' --shard $i/3 --summary sh-$i.jsonl >/dev/null 2>&1
done
python3 -c "
import json
idx = [[r['index'] for r in map(json.loads, open(f'sh-{i}.jsonl'))] for i in range(3)]
assert idx == [[0, 3], [1, 4], [2, 5]], idx
" && ok || fail "shards: $(cat sh-*.jsonl)"
expect 4 "6 jobs: 5 ok, 0 skipped (complete), 1 failed, 0 missing" "$cli" batch merge -o merged.jsonl sh-0.jsonl sh-1.jsonl sh-2.jsonl
[ "$(wc -l <merged.jsonl)" -eq 6 ] && ok || fail "merged summary lines"
expect 4 "6 jobs: 3 ok, 0 skipped (complete), 1 failed, 2 missing (indices 1, 4)" "$cli" batch merge sh-0.jsonl sh-2.jsonl
expect 4 "7 jobs: 6 ok, 0 skipped (complete), 1 failed, 0 missing" "$cli" batch merge s3.jsonl

# 7. Ctrl-C cancels running jobs cleanly, starts no more, writes the summary, exits 130.
"$cli" "${faulty[@]}" batch --manifest slow.jsonl -o x -j 2 --summary sc.jsonl >/dev/null 2>"$work/cerr" &
pid=$!
sleep 0.3
rm -f k/*.glb k/*.json
sleep 0.1; kill -INT "$pid"; wait "$pid"; rc=$?
[ "$rc" -eq 130 ] && ok || fail "Ctrl-C exit $rc"
grep -q "not started" "$work/cerr" && ok || fail "Ctrl-C summary line: $(cat "$work/cerr")"

# 8. JSON progress: batch_progress lines with running files, one job line per file.
"$cli" "${faulty[@]}" batch --manifest slow.jsonl -j 2 --progress json --summary sp.jsonl >/dev/null 2>prog.txt
python3 - <<'PY' && ok || fail "json progress: $(head -c 800 prog.txt)"
import json
lines = [json.loads(l) for l in open("prog.txt") if l.startswith("{")]
prog = [l for l in lines if l["type"] == "batch_progress"]
jobs = [l for l in lines if l["type"] == "job"]
assert len(jobs) == 12 and all(j["status"] in ("ok", "skipped") for j in jobs)
assert any(p["running"] and 0 < p["running"][0]["fraction"] < 1 and p["eta"] is not None for p in prog)
assert all(p["total"] == 12 for p in prog)
PY
"$cli" "${faulty[@]}" batch --manifest slow.jsonl -j 2 --progress bar --summary sb.jsonl >/dev/null 2>bar.txt
grep -q "ETA" bar.txt && grep -q "\[[0-9]*/12\]" bar.txt && ok || fail "progress bar: $(head -c 300 bar.txt)"

# 9. The Slurm recipe, written but not submitted.
expect 0 "wrote $work/sl/batch.sbatch (6 jobs in 4 array tasks)" "$cli" batch in --op measure.quality -o 'sl-out/{stem}.json' \
  --slurm --slurm-script-only --slurm-dir sl --slurm-tasks 4 --sbatch-arg=--partition=debug
grep -q '^#SBATCH --array=0-3$' sl/batch.sbatch && grep -q '^#SBATCH --partition=debug$' sl/batch.sbatch \
  && grep -q -- '--shard "${SLURM_ARRAY_TASK_ID}/4"' sl/batch.sbatch && [ "$(wc -l <sl/manifest.jsonl)" -eq 6 ] \
  && ok || fail "sbatch script: $(cat sl/batch.sbatch)"

# 10. Usage errors, before any job runs (exit 2).
expect 2 "output pattern 'o/{stam}.glb': unknown placeholder '{stam}' (known: {stem} {name} {ext} {dir} {rel} {index})" \
  "$cli" batch in --op mesh.repair -o 'o/{stam}.glb'
expect 2 "would both write '" "$cli" batch in in/sub --op mesh.repair -o 'o/same.glb'
expect 2 "give -o PATTERN (e.g. 'out/{stem}.glb' or a folder) for the outputs" "$cli" batch in --op mesh.repair
expect 2 "a folder or pattern needs --op OPERATION" "$cli" batch in -o out/
expect 2 "'nothing/*.off' matches no file" "$cli" batch 'nothing/*.off' --op mesh.repair -o out/
expect 2 "--shard must be i/N (0 <= i < N), not '3/3'" "$cli" batch in --op mesh.repair -o o/ --shard 3/3
expect 2 "--memory must be a size of at least 64M (e.g. 4G, 512M), 'auto' or 'none', not 'lots'" \
  "$cli" batch in --op mesh.repair -o o/ --memory lots
echo '{"input": "a.off", "output": "b.glb", "op": "remesh.enet", "params": {"vertices": -3}}' >bad1.jsonl
expect 2 "job 0 (" "$cli" batch --manifest bad1.jsonl
grep -q "'vertices'" .stderr && ok || fail "manifest parameter error names the key: $(cat .stderr)"
echo '{"input": "a.off", "output": "b.glb" "op": 1}' >bad2.jsonl
expect 2 "manifest 'bad2.jsonl' line 1: not JSON" "$cli" batch --manifest bad2.jsonl
echo '{"output": "b.glb", "op": "mesh.repair"}' >bad3.jsonl
expect 2 "manifest 'bad3.jsonl' line 1: no 'input'" "$cli" batch --manifest bad3.jsonl
echo '{"input": "in/fandisk.off", "output": "in/fandisk.off", "op": "mesh.repair"}' >bad4.jsonl
expect 2 "job 0 would overwrite the input '" "$cli" batch --manifest bad4.jsonl
[ ! -e o ] && ok || fail "a refused batch wrote something"

echo "batch: $passed checks passed, $failed failed"
[ "$failed" -eq 0 ]
