#!/bin/bash
# Combines the shards of slurm_array.sbatch into the files one process writes.
# Submit after the array, with the same variables (docs/cluster.md):
#   sbatch --dependency=afterany:<array job id> --export="$vars" scripts/cluster/slurm_merge.sbatch
# afterany: the merge runs however the array ended. Shard k is finished when
# $OUT/shard_k/runs.csv exists; if any is not, this job names them, prints the
# sbatch lines that finish them and merge again, and fails without merging.
#SBATCH --job-name=usvbench-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
#SBATCH --open-mode=append
set -euo pipefail
USVBENCH=${USVBENCH:-usvbench}
SWEEP=${SWEEP:-sweeps/paper_straight_mc.json}
OUT=${OUT:-results/paper_straight_mc}
ARRAY_BASE=${ARRAY_BASE:-1}
[[ ${SHARDS:-} =~ ^[0-9]{1,9}$ ]] && [ "$SHARDS" -ge 1 ] || { echo "slurm_merge: SHARDS must be the number of shards, got '${SHARDS:-}'" >&2; exit 2; }
SHARDS=$((10#$SHARDS))  # 08 is 8, not an octal error
[[ $ARRAY_BASE == 0 || $ARRAY_BASE == 1 ]] || { echo "slurm_merge: ARRAY_BASE must be 0 or 1, got '$ARRAY_BASE'" >&2; exit 2; }
q() { if [[ $1 =~ ^[A-Za-z0-9_./:=,@%+-]+$ ]]; then printf '%s' "$1"; else printf '%q' "$1"; fi; }  # shell-quoted if needed
dirs=() missing=() tasks=""
for ((k = 1; k <= SHARDS; ++k)); do
  dirs+=("$OUT/shard_$k")
  if [ ! -f "$OUT/shard_$k/runs.csv" ]; then
    missing+=("$k/$SHARDS")
    tasks+="${tasks:+,}$((k - 1 + ARRAY_BASE))"
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  vars="ALL,USVBENCH=$USVBENCH,SWEEP=$SWEEP,OUT=$OUT,SHARDS=$SHARDS,ARRAY_BASE=$ARRAY_BASE${RUNS:+,RUNS=$RUNS}"
  echo "slurm_merge: shards not finished: ${missing[*]} (array tasks $tasks); nothing merged. Resubmit them with:" >&2
  echo "cd $(q "${SLURM_SUBMIT_DIR:-$PWD}")" >&2
  echo "jid=\$(sbatch --parsable --array=$tasks --export=$(q "$vars") scripts/cluster/slurm_array.sbatch)" >&2
  echo "sbatch --dependency=afterany:\$jid --export=$(q "$vars") scripts/cluster/slurm_merge.sbatch" >&2
  exit 1
fi
"$USVBENCH" merge "${dirs[@]}" --out "$OUT/merged"
