#!/usr/bin/env bash
# `delone batch --slurm` on a real, single-node Slurm cluster started for this test: munged
# with a private key and socket, slurmctld and slurmd on 127.0.0.1 at free high ports. A job
# array of 4 tasks remeshes 40 CGAL meshes; one task is cancelled mid-way and the batch
# resubmitted with --resume; every output and the merged summary are checked. Every daemon
# started here is stopped by its PID.
set -uo pipefail
cli="$(realpath "$1")" meshes="$(realpath "$2")"
work="$(mktemp -d /tmp/delone-slurm.XXXXXX)"
chmod 755 "$work"
pids=()
stop_daemons() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null
  done
}
trap 'stop_daemons; rm -rf "$work"' EXIT
passed=0
failed=0
fail() { echo "FAIL: $*"; failed=$((failed + 1)); }
ok() { passed=$((passed + 1)); }
die() { echo "FAIL: $*"; for f in "$work"/log/*; do echo "== $f"; tail -20 "$f"; done; exit 1; }
for tool in munged slurmctld slurmd sbatch squeue scancel; do
  command -v "$tool" >/dev/null || die "$tool is missing (Debian packages slurm-wlm and munge)"
done

mkdir -p "$work"/{munge,state,spool,log}
chmod 700 "$work/munge"
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/munge/munge.key"
munged --foreground --force --key-file="$work/munge/munge.key" --socket="$work/munge/socket" \
  --pid-file="$work/munge/munged.pid" --log-file="$work/log/munged.log" --seed-file="$work/munge/seed" \
  >>"$work/log/munged.out" 2>&1 &
pids+=($!)

free_port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
node="$(hostname -s)"
cpus="$(nproc)"
export SLURM_CONF="$work/slurm.conf"
cat >"$SLURM_CONF" <<CONF
ClusterName=delone-test
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$work/munge/socket
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SlurmctldTimeout=30
SlurmdTimeout=30
KillWait=5
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
for _ in $(seq 50); do [ -S "$work/munge/socket" ] && break; sleep 0.1; done
slurmctld -D -f "$SLURM_CONF" >>"$work/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N "$node" >>"$work/log/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 120); do
  sinfo -h -o '%T' 2>/dev/null | grep -q idle && break
  sleep 0.5
done
sinfo -h -o '%T' | grep -q idle || die "the node did not come up: $(sinfo 2>&1)"
ok

wait_for_job() { # job id, seconds
  for _ in $(seq $(($2 * 2))); do
    [ -z "$(squeue -h -j "$1" 2>/dev/null)" ] && return 0
    sleep 0.5
  done
  return 1
}

# 40 of CGAL's demo meshes (the smallest, sorted by name) remeshed to 500 vertices.
cd "$work" || exit 1
ls -S -r "$meshes"/*.off | head -40 | sort >files.txt
[ "$(wc -l <files.txt)" -eq 40 ] || die "fewer than 40 meshes in $meshes"
while read -r f; do
  echo "{\"input\": \"$f\", \"output\": \"out/$(basename "$f" .off).glb\"}"
done <files.txt >manifest.jsonl

submit() {
  "$cli" batch --manifest manifest.jsonl --op remesh.enet --set vertices=500 --slurm --slurm-dir sl --slurm-tasks 4 \
    --jobs 1 --timeout 120 "$@" >submit.txt 2>&1 || die "submit: $(cat submit.txt)"
  sed -n 's/^submitted Slurm job \([0-9]*\):.*/\1/p' submit.txt
}
job=$(submit)
[ -n "$job" ] && grep -q "40 jobs in 4 array tasks" submit.txt && ok || die "no job id: $(cat submit.txt)"

# Cancel task 2 once it has finished at least one file (and before it finishes them all).
for _ in $(seq 240); do
  n=$(grep -c '^ok' sl/logs/task-2.log 2>/dev/null)
  [ "${n:-0}" -ge 1 ] && break
  sleep 0.25
done
scancel "${job}_2"
wait_for_job "$job" 300 || die "the array did not finish: $(squeue)"
n2=$(grep -c '^ok' sl/logs/task-2.log)
[ "$n2" -ge 1 ] && [ "$n2" -lt 10 ] && ok || fail "task 2 was not cancelled mid-way ($n2 of 10 done)"
"$cli" batch merge -o merged1.jsonl sl/summary-*.jsonl >merge1.txt 2>&1
rc=$?
[ "$rc" -eq 4 ] && ok || fail "merge after a cancelled task exited $rc: $(cat merge1.txt)"
python3 - <<'PY' && ok || fail "first merge: $(cat merge1.txt)"
import json
recs = {r["index"]: r for r in map(json.loads, open("merged1.jsonl"))}
# Tasks 0, 1, 3 did all of theirs; task 2 (indices 2, 6, ..., 38) did some, the rest cancelled or never started.
assert all(recs[i]["status"] == "ok" for i in range(40) if i % 4 != 2)
t2 = [recs.get(i, {}).get("status") for i in range(2, 40, 4)]
assert 1 <= t2.count("ok") < 10, t2
PY

# Resubmit with --resume: the complete outputs are skipped, task 2's rest is done.
job2=$(submit --resume)
wait_for_job "$job2" 300 || die "the resumed array did not finish: $(squeue)"
"$cli" batch merge -o merged.jsonl sl/summary-*.jsonl >merge2.txt 2>&1 && ok || fail "final merge: $(cat merge2.txt)"
python3 - "$cli" <<'PY' && ok || fail "outputs after resume"
import json, subprocess, sys
cli = sys.argv[1]
recs = [json.loads(l) for l in open("merged.jsonl")]
assert [r["index"] for r in recs] == list(range(40)), [r["index"] for r in recs]
statuses = [r["status"] for r in recs]
assert statuses.count("skipped") >= 30 and set(statuses) <= {"ok", "skipped"}, statuses
for r in recs:
    rep = json.load(open(r["report"]))
    assert rep["status"] == "ok" and rep["params"]["vertices"] == 500, r["output"]
    info = json.loads(subprocess.run([cli, "info", "--json", r["output"]], capture_output=True, text=True, check=True).stdout)
    assert (info["vertices"], info["triangles"]) == (rep["output"]["vertices"], rep["output"]["triangles"]), r["output"]
print("40 outputs complete; statuses:", {s: statuses.count(s) for s in set(statuses)})
PY
grep -q "^40 jobs: 10 ok, 30 skipped (complete), 0 failed, 0 missing" merge2.txt \
  || grep -q "^40 jobs: [0-9]* ok, [0-9]* skipped (complete), 0 failed, 0 missing" merge2.txt && ok || fail "merge counts: $(cat merge2.txt)"
[ -z "$(find out -name '*.tmp*')" ] && ok || fail "temporaries left: $(find out -name '*.tmp*')"

stop_daemons
for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && fail "daemon $p still running"; done
pids=()
echo "slurm: $passed checks passed, $failed failed"
[ "$failed" -eq 0 ]
