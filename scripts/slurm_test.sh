#!/usr/bin/env bash
# The cluster recipes of docs/cluster.md on a real single-node Slurm: starts
# munged, slurmctld and slurmd on this host (configuration
# scripts/cluster/test/slurm.conf.in, everything under one temporary folder),
# then submits the shipped scripts as the doc says and checks that the merged
# files equal one `usvbench montecarlo` process byte for byte:
#   1. the array and its afterany merge;
#   2. one array task cancelled while it runs, recovered with the lines the
#      merge job prints;
#   3. one array task requeued while it runs (scontrol requeue);
#   4. a 2-rank usvbench-mpi job under srun --mpi=pmix (slurm_mpi.sbatch);
#   5. the same under mpirun inside the allocation.
# Installs slurm-wlm and munge when absent (apt-get, as root). Fails, saying
# why, when Slurm cannot start. Stops every daemon it started by PID and
# removes its folder on every exit path.
# Usage: scripts/slurm_test.sh [BUILD_DIR]   (default build; needs usvbench and usvbench-mpi)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
BUILD=$(cd "${1:-build}" 2>/dev/null && pwd) || { echo "slurm_test: FAIL: no build folder ${1:-build}" >&2; exit 1; }
USVBENCH=$BUILD/usvbench
USVBENCH_MPI=$BUILD/usvbench-mpi
WAIT=${SLURM_TEST_WAIT:-300}  # seconds any one wait may take

fail() { echo "slurm_test: FAIL: $*" >&2; exit 1; }
say() { echo "slurm_test: [${SECONDS}s] $*"; }
for b in "$USVBENCH" "$USVBENCH_MPI"; do [ -x "$b" ] || fail "$b is missing: build it first"; done

# --- packages ---
need=()
command -v slurmctld >/dev/null && command -v slurmd >/dev/null && command -v sbatch >/dev/null || need+=(slurm-wlm)
command -v munged >/dev/null || need+=(munge)
if [ ${#need[@]} -gt 0 ]; then
  [ "$(id -u)" = 0 ] || fail "${need[*]} not installed and not root: apt-get install ${need[*]}"
  say "installing ${need[*]}"
  export DEBIAN_FRONTEND=noninteractive
  # The packages' scripts would start the system's munged (and slurmd once
  # configured) through invoke-rc.d; a policy-rc.d that says "no" (101) for
  # the length of the install keeps them from leaving daemons behind.
  policy=""
  if [ ! -e /usr/sbin/policy-rc.d ]; then
    policy=/usr/sbin/policy-rc.d
    trap 'rm -f "$policy"' EXIT
    printf '#!/bin/sh\nexit 101\n' >"$policy" && chmod 755 "$policy" || fail "cannot write $policy"
  fi
  ok=1
  apt-get install -y --no-install-recommends "${need[@]}" </dev/null ||
    { apt-get update </dev/null && apt-get install -y --no-install-recommends "${need[@]}" </dev/null; } || ok=0
  [ -z "$policy" ] || rm -f "$policy"
  trap - EXIT
  [ $ok = 1 ] || fail "cannot install ${need[*]}"
fi
[ "$(id -u)" = 0 ] || fail "the daemons run as root (SlurmUser=root): run as root"

# --- a private cluster under $T ---
T=$(mktemp -d /tmp/usvbench_slurm.XXXXXX)
export SLURM_CONF=$T/slurm.conf
stop_all() {
  local rc=$? f p i
  trap - EXIT INT TERM
  if [ -f "$T/slurmctld.pid" ]; then  # end our jobs first: their steps outlive slurmd
    scancel --quiet --user="$(id -un)" 2>/dev/null || true
    for ((i = 0; i < 30; ++i)); do [ -z "$(squeue -h -o %A 2>/dev/null)" ] && break; sleep 1; done
  fi
  if [ $rc -ne 0 ]; then
    for f in "$T"/log/*.log "$T"/work/*.out; do
      [ -f "$f" ] && { echo "--- $f (last 30 lines)"; tail -n 30 "$f"; }
    done >&2
  fi
  for f in slurmd.pid slurmctld.pid munge/munged.pid; do
    [ -f "$T/$f" ] || continue
    p=$(cat "$T/$f")
    [[ $p =~ ^[0-9]+$ ]] || continue
    kill "$p" 2>/dev/null || continue
    for ((i = 0; i < 50; ++i)); do kill -0 "$p" 2>/dev/null || break; sleep 0.2; done
    kill -9 "$p" 2>/dev/null || true
  done
  rm -rf "$T"
  exit $rc
}
trap stop_all EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
chmod 755 "$T"  # munged requires a socket path that every user may traverse
mkdir -p "$T/munge" "$T/state" "$T/spool" "$T/log" "$T/work"
head -c 1024 /dev/urandom >"$T/munge/munge.key"
chmod 400 "$T/munge/munge.key"
munged --key-file="$T/munge/munge.key" --socket="$T/munge/munge.socket" --pid-file="$T/munge/munged.pid" \
  --log-file="$T/log/munged.log" --seed-file="$T/munge/munged.seed" || fail "munged did not start"

port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
port=$((20000 + $$ % 20000))
while ! port_free "$port" || ! port_free $((port + 1)); do port=$((port + 2)); done
host=$(hostname -s)
sed -e "s|@HOST@|$host|g" -e "s|@DIR@|$T|g" -e "s|@CTLD_PORT@|$port|" -e "s|@SLURMD_PORT@|$((port + 1))|" \
  -e "s|@CPUS@|2|" "$ROOT/scripts/cluster/test/slurm.conf.in" >"$SLURM_CONF"
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start"
for ((i = 0; ; ++i)); do
  [ "$(sinfo -h -n "$host" -o %T 2>/dev/null)" = idle ] && break
  [ $i -lt 60 ] || fail "Slurm did not start: node $host not idle after 60 s ($(sinfo -h -o '%T %E' 2>&1))"
  sleep 1
done
say "Slurm $(sinfo --version | cut -d' ' -f2) up on $host (ports $port, $((port + 1)))"

# --- helpers ---
# The distinct states of a job's tasks, from the controller (no accounting here).
states() { scontrol -o show job "$1" | grep -o 'JobState=[A-Z_]*' | cut -d= -f2 | sort -u | paste -sd' '; }
# Waits until job $1 (all its tasks) has left the queue.
wait_job() {
  local i
  for ((i = 0; i < WAIT; ++i)); do
    [ -z "$(squeue -h -j "$1" -o %i 2>/dev/null)" ] && return 0
    sleep 1
  done
  fail "job $1 still queued after ${WAIT}s: $(states "$1")"
}
# Waits until array task $1 runs and its shard folder $2 holds at least one
# journal row but no runs.csv, i.e. the task is inside the sweep.
wait_inside() {
  local i
  for ((i = 0; i < WAIT * 10; ++i)); do
    if [ "$(squeue -h -j "$1" -o %T 2>/dev/null)" = RUNNING ] && [ -f "$2/runs.journal.csv" ] &&
      [ "$(wc -l <"$2/runs.journal.csv")" -ge 2 ]; then
      [ ! -f "$2/runs.csv" ] || fail "$1 finished before it could be interrupted: make the test sweep longer"
      return 0
    fi
    sleep 0.1
  done
  fail "task $1 never ran inside its sweep in ${WAIT}s: $(states "$1")"
}
same_as_single() {
  local f
  for f in runs.csv summary.json summary.csv paired.json paired.csv report.md; do
    cmp -s "$T/work/single/$f" "$1/$f" || fail "$1/$f differs from one process's ($2)"
  done
  say "$2: files byte-identical to one process"
}

# --- the sweep: 16 runs x 4 configurations, 40 s horizon, 4 shards of a few seconds each ---
cd "$T/work"
ln -s "$ROOT/scripts" scripts  # the doc's commands, run from a folder of their own
PYTHON=$(command -v /usr/bin/python3 || command -v python3) || fail "python3 is needed to write the test sweep"
"$PYTHON" - "$ROOT" <<'EOF' || fail "cannot write the test sweep"
import json, sys
root = sys.argv[1]
s = json.load(open(root + "/sweeps/paper_straight_mc.json"))
base = json.load(open(root + "/scenarios/paper_straight.json"))
base["simulation"]["t_final"] = 40
s["base"], s["runs"] = base, 16
json.dump(s, open("sweep.json", "w"), indent=2)
EOF
SWEEP=$T/work/sweep.json
"$USVBENCH" montecarlo "$SWEEP" --out single --threads 2 >single.log 2>&1 ||
  fail "one process: $(tail -n 3 single.log)"
vars_for() { echo "ALL,USVBENCH=$USVBENCH,SWEEP=$SWEEP,OUT=$1,SHARDS=4,ARRAY_BASE=$2"; }

# 1. The array and its merge, as docs/cluster.md submits them (0-based array).
vars=$(vars_for results/clean 0)
jid=$(sbatch --parsable --array=0-3 --export="$vars" scripts/cluster/slurm_array.sbatch)
mid=$(sbatch --parsable --dependency=afterany:"$jid" --export="$vars" scripts/cluster/slurm_merge.sbatch)
wait_job "$jid"
wait_job "$mid"
[ "$(states "$mid")" = COMPLETED ] || fail "clean merge job: $(states "$mid")"
for k in 1 2 3 4; do  # array task k - 1 holds shard k
  [ "$(cat results/clean/shard_$k/shard.json)" = "{\"k\":$k,\"n\":4}" ] || fail "results/clean/shard_$k holds $(cat results/clean/shard_$k/shard.json)"
done
same_as_single results/clean/merged "array 0-3 + afterany merge"

# 2. A task cancelled while it runs: the merge job names it and prints the lines that recover.
vars=$(vars_for results/cancel 1)
jid=$(sbatch --parsable --array=1-4 --export="$vars" scripts/cluster/slurm_array.sbatch)
mid=$(sbatch --parsable --dependency=afterany:"$jid" --export="$vars" scripts/cluster/slurm_merge.sbatch)
wait_inside "${jid}_2" results/cancel/shard_2
scancel "${jid}_2"
wait_job "$jid"
wait_job "$mid"
[ "$(states "$mid")" = FAILED ] || fail "merge after a cancelled task: $(states "$mid"), expected FAILED"
log=slurm-$mid.out
grep -q "shards not finished: 2/4 (array tasks 2); nothing merged" "$log" || fail "$log does not name shard 2/4"
line1="jid=\$(sbatch --parsable --array=2 --export=$vars scripts/cluster/slurm_array.sbatch)"
line2="sbatch --dependency=afterany:\$jid --export=$vars scripts/cluster/slurm_merge.sbatch"
grep -qxF "$line1" "$log" && grep -qxF "$line2" "$log" || fail "$log does not print the resubmission lines"
jid=$(sbatch --parsable --array=2 --export="$vars" scripts/cluster/slurm_array.sbatch)  # line1, as printed
mid=$(sbatch --parsable --dependency=afterany:"$jid" --export="$vars" scripts/cluster/slurm_merge.sbatch)  # line2
wait_job "$jid"
wait_job "$mid"
[ "$(states "$mid")" = COMPLETED ] || fail "merge after the resubmission: $(states "$mid")"
again=$(sed -n 's/^montecarlo: 16 tasks (\([0-9]*\) run now.*/\1/p' "slurm-${jid}_2.out")
[ -n "$again" ] && [ "$again" -lt 16 ] || fail "the resubmitted task did not resume: ${again:-no} tasks run"
same_as_single results/cancel/merged "task 2 cancelled, resubmitted as printed"

# 3. A task requeued while it runs (as preemption or a node failure would).
vars=$(vars_for results/requeue 1)
jid=$(sbatch --parsable --array=1-4 --export="$vars" scripts/cluster/slurm_array.sbatch)
mid=$(sbatch --parsable --dependency=afterany:"$jid" --export="$vars" scripts/cluster/slurm_merge.sbatch)
wait_inside "${jid}_3" results/requeue/shard_3
scontrol requeue "${jid}_3"
# Slurm holds a requeued job for about 2 min (Reason=BeginTime): once it is
# pending again, start it at once, as docs/cluster.md says.
for ((i = 0; ; ++i)); do
  [ "$(squeue -h -j "${jid}_3" -o %T 2>/dev/null)" = PENDING ] && break
  [ $i -lt $((WAIT * 10)) ] || fail "${jid}_3 not pending after the requeue: $(states "${jid}_3")"
  sleep 0.1
done
scontrol update JobId="${jid}_3" StartTime=now
wait_job "$jid"
wait_job "$mid"
[ "$(states "$mid")" = COMPLETED ] || fail "merge after a requeue: $(states "$mid")"
[ "$(grep -c '^slurm_array: shard 3/4' "slurm-${jid}_3.out")" = 2 ] || fail "slurm-${jid}_3.out does not hold both attempts"
grep -q '^slurm_array: shard 3/4, .*restart 1,' "slurm-${jid}_3.out" || fail "no restart 1 in slurm-${jid}_3.out"
# The second attempt resumed: it ran only the tasks the first one had not journalled.
again=$(sed -n 's/^montecarlo: 16 tasks (\([0-9]*\) run now.*/\1/p' "slurm-${jid}_3.out" | tail -n 1)
[ -n "$again" ] && [ "$again" -lt 16 ] || fail "the requeued task did not resume: ${again:-no} tasks run in its second attempt"
same_as_single results/requeue/merged "task 3 requeued while running"

# 4. Two MPI ranks under srun --mpi=pmix.
srun --mpi=list 2>&1 | grep -qw pmix || fail "srun --mpi=list does not offer pmix: $(srun --mpi=list 2>&1 | tr '\n' ' ')"
jid=$(sbatch --parsable --nodes=1 --ntasks-per-node=2 --cpus-per-task=1 \
  --export="ALL,USVBENCH_MPI=$USVBENCH_MPI,SWEEP=$SWEEP,OUT=results/mpi" scripts/cluster/slurm_mpi.sbatch)
wait_job "$jid"
[ "$(states "$jid")" = COMPLETED ] || fail "MPI job: $(states "$jid")"
grep -q "usvbench-mpi: 2 ranks" "slurm-$jid.out" || fail "slurm-$jid.out: the job did not run 2 ranks"
same_as_single results/mpi "2 ranks under srun --mpi=pmix"

# 5. The doc's alternative where no PMIx plug-in exists: mpirun inside the allocation.
cmd="mpirun --allow-run-as-root $(printf '%q' "$USVBENCH_MPI") montecarlo $(printf '%q' "$SWEEP") --out results/mpirun --resume --threads 1"
jid=$(sbatch --parsable --nodes=1 --ntasks-per-node=2 --cpus-per-task=1 --wrap="$cmd")
wait_job "$jid"
[ "$(states "$jid")" = COMPLETED ] || fail "mpirun job: $(states "$jid")"
grep -q "usvbench-mpi: 2 ranks" "slurm-$jid.out" || fail "slurm-$jid.out: mpirun did not start 2 ranks"
same_as_single results/mpirun "2 ranks under mpirun in sbatch"
say "all passed"
