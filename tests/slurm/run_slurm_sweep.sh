#!/usr/bin/env bash
# A tiny sweep on a real Slurm (scripts/test.sh runs it after the release tests).
#
# Installs slurm-wlm and munge with apt-get when they are missing, then runs a private
# single-node cluster from a temporary folder: munged with its own key, socket, pid and log;
# slurmctld and slurmd on this machine (loopback, ports 16817/16818, SlurmUser=root,
# proctrack/linuxproc, task/none, no cgroups, no accounting database) in the foreground in the
# background of this script, their pids kept; every client reads the configuration through
# SLURM_CONF.  It waits until sinfo shows the node idle, runs `scarp sweep ... --slurm` on two
# dips x two seeds of a tiny bed, waits for the jobs (squeue, with a timeout), checks the job
# states, the folders and the sweep summary, and stops the daemons it started by their pids in a
# trap, whether the test passed or not.  Daemons that do not start fail the test with their own
# log lines.  Usage: tests/slurm/run_slurm_sweep.sh [path/to/scarp]   (about 30 s)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
scarp=$(realpath "${1:-$root/build/release/scarp}")
[ -x "$scarp" ] || { echo "slurm test: no scarp binary at $scarp" >&2; exit 1; }
t0=$(date +%s)

"$root/scripts/apt-install-missing.sh" "slurm test" slurmctld slurmd slurm-client munge

tmp=$(mktemp -d /tmp/scarp_slurm.XXXXXX)
chmod 700 "$tmp"
pids=()
status=1
dump_logs() {
  for f in munged.log slurmctld.log slurmd.log; do
    [ -f "$tmp/$f" ] && { echo "---- $f (last 25 lines)" >&2; tail -n 25 "$tmp/$f" >&2; }
  done
  for f in "$tmp"/sweep/sweep/slurm/*.out "$tmp"/sweep/members/*/member.log "$tmp"/sweep/beds/*/bed.log; do
    [ -f "$f" ] && { echo "---- $f (last 10 lines)" >&2; tail -n 10 "$f" >&2; }
  done
  return 0
}
cleanup() {
  [ "$status" -eq 0 ] || dump_logs
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
  done
  rm -rf "$tmp"
  echo "slurm test: $([ "$status" -eq 0 ] && echo PASSED || echo FAILED) in $(( $(date +%s) - t0 )) s" >&2
}
trap cleanup EXIT
fail() { echo "slurm test: $*" >&2; exit 1; }

# munge, private
dd if=/dev/urandom of="$tmp/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge.key"
/usr/sbin/munged --foreground --force --key-file="$tmp/munge.key" --socket="$tmp/munge.socket" \
  --pid-file="$tmp/munged.pid" --log-file="$tmp/munged.log" --seed-file="$tmp/munge.seed" \
  >>"$tmp/munged.log" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$tmp/munge.socket" ] && break; sleep 0.1; done
[ -S "$tmp/munge.socket" ] || fail "munged did not start"

# slurm, single node on the loopback
host=$(hostname -s)
cpus=$(nproc)
mkdir -p "$tmp/state" "$tmp/spool"
export SLURM_CONF=$tmp/slurm.conf
cat >"$SLURM_CONF" <<CONF
ClusterName=scarptest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$tmp/munge.socket
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$tmp/jobcomp.txt
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
SwitchType=switch/none
ReturnToService=2
SlurmdTimeout=60
InactiveLimit=0
KillWait=5
NodeName=scarpnode NodeHostname=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=scarp Nodes=scarpnode Default=YES MaxTime=INFINITE State=UP
CONF
/usr/sbin/slurmctld -D -i -f "$SLURM_CONF" >>"$tmp/slurmctld.log" 2>&1 &
pids+=($!)
/usr/sbin/slurmd -D -N scarpnode -f "$SLURM_CONF" >>"$tmp/slurmd.log" 2>&1 &
pids+=($!)
idle=""
for _ in $(seq 120); do
  for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null || fail "a daemon exited (pid $pid)"; done
  idle=$(sinfo -h -N -o "%N %t" 2>/dev/null | awk '$1 == "scarpnode" {print $2}')
  [ "$idle" = "idle" ] && break
  sleep 0.5
done
[ "$idle" = "idle" ] || fail "the node did not become idle (sinfo: '${idle:-no answer}')"
echo "slurm test: cluster up in $(( $(date +%s) - t0 )) s" >&2

# the sweep
cp "$root/tests/data/tiny-sweep.toml" "$tmp/tiny.toml"
cat >"$tmp/sweep.toml" <<'TOML'
base = "tiny.toml"
seeds = 2
[vary]
"fault.dip_deg" = [45, 60]
TOML
cd "$tmp"
"$scarp" sweep sweep.toml --out "$tmp/sweep" --slurm --partition=scarp --time=10 \
  --cpus-per-run=1 --sbatch-arg=--comment=scarp-test | tee "$tmp/submit.txt"
[ -f "$tmp/sweep/sweep/jobs.json" ] || fail "no jobs.json"
ids=$(grep -o 'job [0-9]*' "$tmp/submit.txt" | awk '{print $2}' | paste -sd,)
[ -n "$ids" ] || fail "no job ids in the submission's output"
for _ in $(seq 240); do
  [ -z "$(squeue -h -j "$ids" 2>/dev/null)" ] && break
  sleep 0.5
done
[ -z "$(squeue -h -j "$ids")" ] || fail "jobs still queued after 120 s: $(squeue -h -j "$ids" -o '%i %T %R' | paste -sd';')"
"$scarp" sweep sweep.toml --out "$tmp/sweep" --status | tee "$tmp/status.txt"

# checks: every job completed, 2 beds for 4 members, the summary
bad=$(grep -o 'JobState=[A-Z_]*' "$tmp/jobcomp.txt" | grep -vc 'JobState=COMPLETED' || true)
ntasks=$(grep -c 'JobState=' "$tmp/jobcomp.txt" || true)
[ "$ntasks" -eq 7 ] || fail "expected 7 finished jobs (2 beds, 4 members, 1 report), jobcomp has $ntasks"
[ "$bad" -eq 0 ] || fail "$bad jobs did not complete: $(grep -v 'JobState=COMPLETED' "$tmp/jobcomp.txt")"
[ "$(ls "$tmp/sweep/beds" | wc -l)" -eq 2 ] || fail "expected 2 beds"
[ "$(ls "$tmp"/sweep/members/*/sweep.done | wc -l)" -eq 4 ] || fail "expected 4 finished members"
grep -q "members finished: 4/4" "$tmp/status.txt" || fail "status does not say 4/4"
python3 - "$tmp/sweep/sweep/summary.json" "$tmp/sweep/sweep/jobs.json" <<'PY' || fail "summary check failed"
import json, sys
s = json.load(open(sys.argv[1])); jobs = json.load(open(sys.argv[2]))
assert s["scheduler"] == "slurm", s["scheduler"]
assert s["jobs"]["members"] == jobs["members"] and s["jobs"]["report"] == jobs["report"], s["jobs"]
assert s["members_done"] == 4 and len(s["groups"]) == 2
for g in s["groups"]:
    m = g["metrics"]["band_width_4g_mm"]
    assert g["n"] == 2 and m["n"] == 2 and m["ci95_low"] < m["mean"] < m["ci95_high"], g
print("slurm test: summary ok:", [(g["values"], round(g["metrics"]["band_width_4g_mm"]["mean"], 3)) for g in s["groups"]])
PY
status=0
