#!/usr/bin/env bash
# The bad-input corpus (tests/data/bad, written by its make_corpus.py) through `convert`,
# `info` and every operation with its defaults, the operations run by `delone batch` (each
# in its own process, 120 s and 4 GB at most): every file either handled (exit 0, output
# complete) or refused with a clear message and exit 2-5; never a crash, a hang, an internal
# error, memory exhausted, a partial output or a temporary file left. `convert` must give
# exactly the exit code and message in expected.tsv (OUT stands for the output's path).
set -uo pipefail
cli="$(realpath "$1")" corpus="$(realpath "$2")"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failed=0
fail() { echo "FAIL: $*"; failed=$((failed + 1)); }
cd "$corpus" || exit 1
files=$(cut -f1 expected.tsv)
[ "$(echo "$files" | wc -l)" -ge 40 ] || fail "the corpus has fewer than 40 files"

# convert and info, with the exact messages.
while IFS=$'\t' read -r f code message; do
  out=$(timeout 60 "$cli" convert "$f" "$work/c.glb" 2>&1)
  rc=$?
  if [ "$rc" -ne "$code" ]; then fail "convert $f exited $rc, expected $code: $out"; continue; fi
  message="${message//OUT/$work/c.glb}"
  if [ "$code" -ne 0 ] && [ "$out" != "delone: error: $message" ]; then
    fail "convert $f: got '$out', expected 'delone: error: $message'"
  fi
  if [ "$code" -ne 0 ] && [ -e "$work/c.glb" ]; then fail "convert $f failed but wrote an output"; fi
  rm -f "$work/c.glb"
  out=$(timeout 60 "$cli" info "$f" 2>&1)
  rc=$?
  # info reads only: a file that reads but that glTF cannot hold is fine for it.
  [ "$rc" -eq "$([ "$code" -eq 3 ] && echo 3 || echo 0)" ] || fail "info $f exited $rc: $out"
done <expected.tsv

if [ "${READERS_ONLY:-0}" = 1 ]; then
  [ "$failed" -eq 0 ] && echo "bad corpus (readers): passed" || echo "bad corpus (readers): $failed failure(s)"
  [ "$failed" -eq 0 ]
  exit
fi

# Every operation on every file.
python3 - "$cli" "$work" $files <<'PY'
import json, os, subprocess, sys
cli, work, files = sys.argv[1], sys.argv[2], sys.argv[3:]
ops = json.loads(subprocess.run([cli, "ops", "--json"], capture_output=True, text=True, check=True).stdout)
with open(f"{work}/manifest.jsonl", "w") as m:
    for f in files:
        for op in ops:
            inputs = [os.path.abspath(f)] * max(1, op["min_inputs"])
            ext = "glb" if op["produces_mesh"] else "json"
            m.write(json.dumps({"input": inputs, "op": op["id"], "output": f"{work}/out/{f}.{op['id']}.{ext}"}) + "\n")
PY
"$cli" batch --manifest "$work/manifest.jsonl" -j 2 --timeout 120 --memory 4G --summary "$work/summary.jsonl" \
  --progress none >"$work/batch.txt" 2>&1
python3 - "$cli" "$work" <<'PY' || failed=$((failed + 1))
import glob, json, os, subprocess, sys
cli, work = sys.argv[1], sys.argv[2]
recs = [json.loads(l) for l in open(f"{work}/summary.jsonl")]
readable = {l.split("\t")[0] for l in open("expected.tsv") if l.split("\t")[1] == "0"}
bad, handled, refused = [], 0, 0
for r in recs:
    what = f"{r['op']} on {os.path.basename(r['inputs'][0])}"
    if r["status"] == "ok":
        handled += 1
        if r["output"]:
            info = subprocess.run([cli, "info", "--json", r["output"]], capture_output=True, text=True)
            if info.returncode != 0:
                bad.append(f"{what}: its output does not read back: {info.stderr.strip()}")
        continue
    refused += 1
    reason = r.get("reason", "")
    name = os.path.basename(r["inputs"][0])
    if name not in readable and r.get("exit_code") != 3:
        bad.append(f"{what}: an unreadable file should fail with exit 3, got {r.get('exit_code')}: {reason}")
    if name in readable and r["op"] == "measure.quality" and "point set" not in reason:
        bad.append(f"{what}: measure.quality measures any readable mesh, but: {reason}")
    if r.get("failure") != "exit" or r.get("exit_code") not in (2, 3, 4, 5):
        bad.append(f"{what}: {r.get('failure')} (exit {r.get('exit_code')}, signal {r.get('signal')}): {reason}")
    elif len(reason.split()) < 3 or "internal error" in reason or "exception" in reason:
        bad.append(f"{what}: unclear message '{reason}'")
    if r["output"] and os.path.exists(r["output"]):
        bad.append(f"{what}: failed but left an output")
tmp = glob.glob(f"{work}/out/*.tmp*")
if tmp:
    bad.append(f"temporary files left: {tmp[:5]}")
print(f"bad corpus: {len(recs)} runs, {handled} handled, {refused} refused with a message")
for name in sorted(readable):
    mine = [r for r in recs if os.path.basename(r["inputs"][0]) == name]
    print(f"  {name}: " + ", ".join(f"{r['op']} {'ok' if r['status'] == 'ok' else r.get('reason', '')[:90]}" for r in mine))
for b in bad:
    print("FAIL:", b)
sys.exit(1 if bad else 0)
PY
[ "$failed" -eq 0 ] && echo "bad corpus: passed" || echo "bad corpus: $failed failure(s)"
[ "$failed" -eq 0 ]
