#!/bin/bash
# One shard of a Monte Carlo sweep per array task; merge them with slurm_merge.sbatch.
# Submit:  sbatch --array=1-8 scripts/cluster/slurm_array.sbatch
# Shards are numbered k = 1..n (usvbench --shard k/n): use an array starting at 1,
# so that SLURM_ARRAY_TASK_ID is k itself. With --array=0-7 write $((SLURM_ARRAY_TASK_ID + 1)).
#SBATCH --job-name=usvbench-mc
#SBATCH --cpus-per-task=2
#SBATCH --time=02:00:00
set -euo pipefail
USVBENCH=${USVBENCH:-usvbench}
SWEEP=${SWEEP:-sweeps/paper_straight_mc.json}
OUT=${OUT:-results/paper_straight_mc}
"$USVBENCH" montecarlo "$SWEEP" --out "$OUT/shard_$SLURM_ARRAY_TASK_ID" \
  --shard "$((SLURM_ARRAY_TASK_ID))/$SLURM_ARRAY_TASK_COUNT" \
  --threads "${SLURM_CPUS_PER_TASK:-1}" --no-figures ${RUNS:+--runs "$RUNS"}
