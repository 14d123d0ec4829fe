#!/bin/bash
# One shard of a Monte Carlo sweep per array task; merge them with slurm_merge.sbatch.
# Submit (docs/cluster.md):
#   vars=ALL,USVBENCH=$PWD/build/usvbench,SWEEP=sweeps/paper_straight_mc.json,OUT=results/mc,SHARDS=8
#   sbatch --array=1-8 --export="$vars" scripts/cluster/slurm_array.sbatch
# SHARDS is n of --shard k/n. The task with SLURM_ARRAY_TASK_ID = t runs shard
# k = t - ARRAY_BASE + 1 into $OUT/shard_k: ARRAY_BASE=1 (default) for --array=1-n,
# ARRAY_BASE=0 for --array=0-(n-1). Always --resume: a resubmitted, requeued or
# pre-empted task finishes its shard, a finished one is left as it is.
#SBATCH --job-name=usvbench-mc
#SBATCH --cpus-per-task=2
#SBATCH --time=02:00:00
#SBATCH --open-mode=append
set -euo pipefail
USVBENCH=${USVBENCH:-usvbench}
SWEEP=${SWEEP:-sweeps/paper_straight_mc.json}
OUT=${OUT:-results/paper_straight_mc}
ARRAY_BASE=${ARRAY_BASE:-1}
is_count() { [[ $1 =~ ^[0-9]{1,9}$ ]]; }  # checked before any arithmetic on it
is_count "${SHARDS:-}" && [ "$SHARDS" -ge 1 ] || { echo "slurm_array: SHARDS must be the number of shards, got '${SHARDS:-}'" >&2; exit 2; }
SHARDS=$((10#$SHARDS))  # 08 is 8, not an octal error
is_count "${SLURM_ARRAY_TASK_ID:-}" || { echo "slurm_array: SLURM_ARRAY_TASK_ID is not set: submit with sbatch --array" >&2; exit 2; }
[[ $ARRAY_BASE == 0 || $ARRAY_BASE == 1 ]] || { echo "slurm_array: ARRAY_BASE must be 0 or 1, got '$ARRAY_BASE'" >&2; exit 2; }
k=$((10#$SLURM_ARRAY_TASK_ID - ARRAY_BASE + 1))
[ "$k" -ge 1 ] && [ "$k" -le "$SHARDS" ] || { echo "slurm_array: array task $SLURM_ARRAY_TASK_ID is shard $k, outside 1..$SHARDS (ARRAY_BASE=$ARRAY_BASE)" >&2; exit 2; }
echo "slurm_array: shard $k/$SHARDS, job ${SLURM_JOB_ID:-?}, restart ${SLURM_RESTART_COUNT:-0}, $(date -u +%FT%TZ)"
"$USVBENCH" montecarlo "$SWEEP" --out "$OUT/shard_$k" --shard "$k/$SHARDS" --resume \
  --threads "${SLURM_CPUS_PER_TASK:-1}" --no-figures ${RUNS:+--runs "$RUNS"}
