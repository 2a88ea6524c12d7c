#!/usr/bin/env bash
# Runs the README's Slurm recipe for real, on a one-node Slurm cluster stood up here:
#
#   1. installs slurmctld, slurmd, the Slurm client commands and munge when they are missing
#      (Debian packages, through apt-get);
#   2. starts a private munged, slurmctld and slurmd (their own key, socket, ports, state and
#      logs in a temporary directory; nothing under /etc is used) for one node of 2 CPUs;
#   3. submits sweeps/slurm/smoke.yaml as a job array of sweeps/slurm/sweep.sbatch, one shard
#      per task, and prints the states the tasks go through;
#   4. cancels one task once it has written a run record but before it is done, checks that
#      `rally merge` refuses the shards while runs are missing, submits that task again, checks
#      that it skips the runs it had finished (their records untouched) and that merge then
#      succeeds;
#   5. runs the same sweep unsharded and checks that the merged results equal it in every figure
#      but the wall-clock ones.
#
# Exit 0 when every check holds, 1 when one fails, 77 when the cluster cannot be stood up here
# (not root, no apt-get to install the packages, or the daemons do not come up) so that a caller
# can tell "skipped" from "failed".
#
# Environment: RALLY, the rally binary (default target/release/rally, relative to the
# repository root); KEEP_WORK=1 keeps the temporary directory (it is kept anyway on failure).
set -euo pipefail
cd "$(dirname "$0")/../.."
ROOT=$PWD
START_US=${EPOCHREALTIME/./}
SHARDS=2
CPUS_PER_TASK=1
NODE_CPUS=2
SWEEP=sweeps/slurm/smoke.yaml
JOB_SCRIPT=sweeps/slurm/sweep.sbatch
# The shard that is stopped part-way and submitted again.
VICTIM=1

# Seconds since the start, for the log.
elapsed_ds() { echo $(((${EPOCHREALTIME/./} - START_US) / 100000)); } # tenths of a second
ts() { local d; d=$(elapsed_ds); printf '[%4d.%ds]' $((d / 10)) $((d % 10)); }
say() { echo "$(ts) $*"; }
indent() { sed 's/^/    | /'; } # what a job or a command printed
fail() { echo "$(ts) FAILED: $*" >&2; exit 1; }
skip() { echo "$(ts) SKIPPED: $* (the Slurm recipe was not run)"; exit 77; }

RALLY=${RALLY:-target/release/rally}
case $RALLY in /*) ;; *) RALLY=$ROOT/$RALLY ;; esac
[ -x "$RALLY" ] || fail "no rally binary at $RALLY (build it, or set RALLY)"

# --- 1. Packages ---------------------------------------------------------------------------
# slurmd needs root to start jobs as their owner; the other daemons run as root beside it.
[ "$(id -u)" -eq 0 ] || skip "slurmd must run as root"
missing=()
for cmd in slurmctld slurmd sbatch squeue scontrol scancel sinfo munged python3; do
  command -v "$cmd" >/dev/null || missing+=("$cmd")
done
if [ ${#missing[@]} -gt 0 ]; then
  command -v apt-get >/dev/null || skip "missing ${missing[*]} and no apt-get to install them"
  say "installing Slurm and munge (missing: ${missing[*]})"
  # The packages' own services (system munge, slurmctld, slurmd) are not used: the cluster below
  # runs its own daemons on its own configuration.
  if ! { apt-get update -qq &&
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      slurmctld slurmd slurm-client munge python3 >/dev/null; }; then
    skip "could not install slurmctld slurmd slurm-client munge"
  fi
fi
say "$(slurmctld -V), $(munged -V 2>&1 | head -1)"

# --- 2. The cluster ------------------------------------------------------------------------
WORK=$(mktemp -d /tmp/rally-slurm-local.XXXXXX)
# munged refuses a socket directory that not everyone can enter, and files others can write.
chmod 755 "$WORK"
mkdir -p "$WORK"/{munge,state,spool,log,jobs}
SHARED=$WORK/shared # the "shared filesystem" of the recipe: one node, so any directory
mkdir -p "$SHARED"
export SLURM_CONF=$WORK/slurm.conf
PIDS=() # daemons, last started first stopped
JOBIDS=()

cleanup() {
  local rc=$?
  set +e
  # Cancel what is left of our jobs first: a job's slurmstepd outlives a killed slurmd.
  if [ ${#JOBIDS[@]} -gt 0 ]; then
    scancel "${JOBIDS[@]}" 2>/dev/null
    for _ in $(seq 50); do
      [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break
      sleep 0.2
    done
  fi
  for ((i = ${#PIDS[@]} - 1; i >= 0; i--)); do
    kill "${PIDS[$i]}" 2>/dev/null && wait "${PIDS[$i]}" 2>/dev/null
  done
  if [ "$rc" -ne 0 ] && [ "$rc" -ne 77 ]; then
    echo "daemon logs and results kept in $WORK" >&2
  elif [ "${KEEP_WORK:-0}" = 1 ]; then
    echo "kept $WORK"
  else
    rm -rf "$WORK"
  fi
  exit "$rc"
}
trap cleanup EXIT

dd if=/dev/urandom of="$WORK/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$WORK/munge/munge.key"
MUNGE_SOCKET=$WORK/munge/munge.socket
munged -F --socket="$MUNGE_SOCKET" --key-file="$WORK/munge/munge.key" \
  --pid-file="$WORK/munge/munged.pid" --seed-file="$WORK/munge/munged.seed" \
  --log-file="$WORK/log/munged.log" >"$WORK/log/munged.out" 2>&1 &
PIDS+=($!)

# Two free TCP ports, so that a Slurm already on this machine is left alone.
read -r CTLD_PORT SLURMD_PORT < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*(x.getsockname()[1] for x in s))')
NODE=$(hostname -s)
# One node, no accounting database, no cgroups (a container may have none to give): processes are
# tracked through /proc and not pinned, which is why the job script takes --jobs from
# SLURM_CPUS_PER_TASK. config_overrides lets the node claim 2 CPUs whatever the hardware says.
cat >"$SLURM_CONF" <<EOF
ClusterName=rally-local
SlurmctldHost=$NODE(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$MUNGE_SOCKET
StateSaveLocation=$WORK/state
SlurmdSpoolDir=$WORK/spool
SlurmctldPidFile=$WORK/slurmctld.pid
SlurmdPidFile=$WORK/slurmd.pid
SlurmctldLogFile=$WORK/log/slurmctld.log
SlurmdLogFile=$WORK/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
MailProg=/bin/true
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
SlurmdParameters=config_overrides
# Finished jobs stay visible to scontrol for this long (there is no sacct without accounting).
MinJobAge=600
NodeName=$NODE NodeAddr=127.0.0.1 CPUs=$NODE_CPUS State=UNKNOWN
PartitionName=rally Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF

for _ in $(seq 50); do [ -S "$MUNGE_SOCKET" ] && break; sleep 0.1; done
[ -S "$MUNGE_SOCKET" ] || { cat "$WORK/log/munged.out"; skip "munged did not start"; }
slurmctld -D >"$WORK/log/slurmctld.out" 2>&1 &
PIDS+=($!)
slurmd -D >"$WORK/log/slurmd.out" 2>&1 &
PIDS+=($!)
node_state=""
for _ in $(seq 150); do
  node_state=$(sinfo -h -n "$NODE" -o %T 2>/dev/null || true)
  [ "$node_state" = idle ] && break
  sleep 0.2
done
if [ "$node_state" != idle ]; then
  tail -n 20 "$WORK"/log/*.out >&2
  skip "the node did not come up (state: ${node_state:-none})"
fi
say "cluster up: munged, slurmctld (port $CTLD_PORT), slurmd (port $SLURMD_PORT) as pids ${PIDS[*]}"
sinfo

# --- Helpers -------------------------------------------------------------------------------
# "task STATE" for every task of the array job $1, from the controller (no accounting here).
task_states() {
  { scontrol show job -o "$1" 2>/dev/null || true; } | awk '{
    t = ""; s = ""
    for (i = 1; i <= NF; i++) {
      if ($i ~ /^ArrayTaskId=/) t = substr($i, 13)
      if ($i ~ /^JobState=/) s = substr($i, 10)
    }
    print t, s }' | sort -n
}
terminal() { [[ $1 =~ ^(COMPLETED|CANCELLED|FAILED|TIMEOUT|NODE_FAIL|PREEMPTED|OUT_OF_MEMORY|BOOT_FAIL|DEADLINE)$ ]]; }
# Prints the states of job $1's tasks as they change; stops when all are finished. With $2, stops
# task $2 as soon as it has written a run record (the fault of step 4).
watch_job() {
  local job=$1 victim=${2:-} seen="" now states line done_all cancelled=""
  for _ in $(seq 1500); do # 0.1 s apart: five minutes at most
    states=$(task_states "$job")
    now=$(echo "$states" | paste -sd, -)
    if [ "$now" != "$seen" ]; then
      say "job $job: ${now//,/, }"
      seen=$now
    fi
    if [ -n "$victim" ] && [ -z "$cancelled" ] &&
      echo "$states" | grep -qx "$victim RUNNING" &&
      [ "$(records "$victim")" -ge 1 ]; then
      say "task $victim has $(records "$victim") run record(s): scancel ${job}_${victim}"
      scancel "${job}_${victim}"
      cancelled=1
    fi
    done_all=1
    while read -r line; do
      terminal "${line#* }" || done_all=""
    done <<<"$states"
    [ -n "$states" ] && [ -n "$done_all" ] && return 0
    sleep 0.1
  done
  fail "job $job did not finish in five minutes"
}
state_of() { task_states "$1" | awk -v t="$2" '$1 == t { print $2 }'; }
NAME=$(basename "$SWEEP" .yaml) # the sweep's results directory (it sets no name:)
runs_dir() { echo "$SHARED/shard-$1/$NAME/runs"; }
records() {
  local n=0 f
  for f in "$(runs_dir "$1")"/r*.json; do [ -e "$f" ] && n=$((n + 1)); done
  echo "$n"
}
# path, inode and mtime of every record of shard $1: a run done again replaces its file.
fingerprint() { find "$(runs_dir "$1")" -maxdepth 1 -name 'r*.json' -printf '%f %i %T@\n' | sort; }
# Submits the tasks $1 of the job script; the job's id in JOB_ID (set here, not printed, so that
# JOBIDS, which the cleanup cancels, is kept by this shell rather than a subshell's).
submit() {
  local id
  id=$(sbatch --parsable --array="$1" --cpus-per-task="$CPUS_PER_TASK" --chdir="$ROOT" \
    --output="$WORK/jobs/shard-%a-job-%A.out" \
    --export=ALL,RALLY="$RALLY",SWEEP="$SWEEP",SHARDS="$SHARDS",RESULTS="$SHARED" \
    "$JOB_SCRIPT")
  JOB_ID=${id%%;*}
  JOBIDS+=("$JOB_ID")
}
merge() { "$RALLY" merge "$SHARED"/shard-*/"$NAME" --out "$SHARED/merged"; }

# --- 3. The array, and 4. one task stopped part-way ----------------------------------------
submit "0-$((SHARDS - 1))"
JOB=$JOB_ID
say "submitted $SWEEP as array job $JOB: $SHARDS tasks, $CPUS_PER_TASK CPU each ($JOB_SCRIPT)"
watch_job "$JOB" "$VICTIM"
recs=("$(runs_dir 0)"/r*.json)
[ -e "${recs[0]}" ] || fail "task 0 wrote no run records (its log: $WORK/jobs/shard-0-job-$JOB.out)"
GRID=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["grid_size"])' "${recs[0]}")
in_shard() { echo $(((GRID - $1 + SHARDS - 1) / SHARDS)); } # indices i < GRID, i mod SHARDS = $1
for t in $(seq 0 $((SHARDS - 1))); do
  say "task $t: $(state_of "$JOB" "$t"), $(records "$t") of $(in_shard "$t") runs recorded"
  indent <"$WORK/jobs/shard-$t-job-$JOB.out"
  if [ "$t" -ne "$VICTIM" ]; then
    [ "$(state_of "$JOB" "$t")" = COMPLETED ] || fail "task $t did not complete"
    [ "$(records "$t")" -eq "$(in_shard "$t")" ] || fail "task $t left runs undone"
  fi
done
[ "$(state_of "$JOB" "$VICTIM")" = CANCELLED ] ||
  fail "task $VICTIM was not cancelled (it finished before it could be stopped: longer runs needed)"
KEPT=$(records "$VICTIM")
{ [ "$KEPT" -ge 1 ] && [ "$KEPT" -lt "$(in_shard "$VICTIM")" ]; } ||
  fail "task $VICTIM was stopped with $KEPT of $(in_shard "$VICTIM") runs: not part-way"

say "merge while shard $VICTIM misses runs: rally merge $SHARED/shard-*/$NAME --out $SHARED/merged"
set +e
out=$(merge 2>&1)
rc=$?
set -e
indent <<<"$out"
[ "$rc" -ne 0 ] || fail "merge accepted shards with runs missing"
echo "$out" | grep -q 'missing' || fail "merge failed for another reason than the missing runs"
say "merge refused, exit status $rc"

# --- 4. The stopped task again -------------------------------------------------------------
BEFORE=$(fingerprint "$VICTIM")
submit "$VICTIM"
JOB2=$JOB_ID
say "submitted task $VICTIM again as job $JOB2 (same script, SHARDS=$SHARDS, RESULTS)"
watch_job "$JOB2"
LOG2=$WORK/jobs/shard-$VICTIM-job-$JOB2.out
indent <"$LOG2"
[ "$(state_of "$JOB2" "$VICTIM")" = COMPLETED ] || fail "the resubmitted task did not complete"
[ "$(records "$VICTIM")" -eq "$(in_shard "$VICTIM")" ] || fail "the resubmitted task left runs undone"
grep -q "$(in_shard "$VICTIM") runs in this shard, $KEPT already done, $(($(in_shard "$VICTIM") - KEPT)) run now" "$LOG2" ||
  fail "the resubmitted task did not skip exactly the $KEPT finished runs"
# The records kept from the cancelled task must be the very same files, not written again.
AFTER=$(fingerprint "$VICTIM")
while read -r rec; do
  grep -qxF "$rec" <<<"$AFTER" || fail "record changed by the resumed task: $rec"
done <<<"$BEFORE"
say "task $VICTIM resumed: its $KEPT finished run(s) skipped, records untouched (name inode mtime):"
indent <<<"$BEFORE"

say "merge again"
merge | indent || fail "merge refused the complete shards"
say "merge accepted all $GRID runs"

# --- 5. Against the sweep unsharded --------------------------------------------------------
say "the same sweep unsharded: rally sweep $SWEEP --jobs $NODE_CPUS"
"$RALLY" sweep "$SWEEP" --jobs "$NODE_CPUS" --quiet --out "$WORK/unsharded" | indent ||
  fail "the unsharded sweep failed"
python3 - "$SHARED/merged" "$WORK/unsharded/$NAME" <<'EOF' || fail "the merged shards differ from the unsharded sweep"
"""Merged against unsharded: results.json, results.csv and table.md must agree in everything but
what the machine's speed and the number of concurrent runs decide."""
import csv, json, sys

merged, whole = sys.argv[1], sys.argv[2]
# Wall-clock figures, and how they were measured: the thread count and whether the loop
# pipelined its stages (both follow --jobs; neither changes a result).
METRICS_CLOCK = {"estimator_ms_per_update", "real_time_factor"}
COMPUTE_CLOCK = {"wall_s", "stage_ms", "real_time_factor", "threads", "pipelined"}

def strip(run):
    run = json.loads(json.dumps(run))
    for k in METRICS_CLOCK:
        run["metrics"].pop(k)
    for k in COMPUTE_CLOCK:
        run["summary"]["compute"].pop(k)
    return run

def diff(a, b, path=""):
    if type(a) is not type(b):
        return [f"{path}: {a!r} vs {b!r}"]
    if isinstance(a, dict):
        out = [f"{path}.{k}: only in one" for k in sorted(a.keys() ^ b.keys())]
        for k in sorted(a.keys() & b.keys()):
            out += diff(a[k], b[k], f"{path}.{k}")
        return out
    if isinstance(a, list):
        if len(a) != len(b):
            return [f"{path}: {len(a)} vs {len(b)} items"]
        return [d for i, (x, y) in enumerate(zip(a, b)) for d in diff(x, y, f"{path}[{i}]")]
    return [] if a == b else [f"{path}: {a!r} vs {b!r}"]

problems = []
m = json.load(open(f"{merged}/results.json"))
w = json.load(open(f"{whole}/results.json"))
problems += diff([strip(r) for r in m], [strip(r) for r in w], "results.json")

def rows(d):
    with open(f"{d}/results.csv") as f:
        return [{k: v for k, v in r.items() if k not in METRICS_CLOCK} for r in csv.DictReader(f)]

problems += diff(rows(merged), rows(whole), "results.csv")

def table(d):  # the last two columns are ms / update and RTF
    lines = open(f"{d}/table.md").read().splitlines()
    return [l.rsplit("|", 3)[0] if l.startswith("|") else l for l in lines]

problems += diff(table(merged), table(whole), "table.md")

for p in problems[:20]:
    print("    differs:", p)
if problems:
    sys.exit(f"merged and unsharded results differ in {len(problems)} place(s)")
print(f"    {len(m)} runs: results.json, results.csv and table.md equal, wall-clock figures aside "
      f"(ignored: {', '.join(sorted(METRICS_CLOCK))}; summary.compute {', '.join(sorted(COMPUTE_CLOCK))})")
EOF
say "merged shards equal the unsharded sweep"
say "all checks passed in $(($(elapsed_ds) / 10)) s"
