#!/bin/bash
# Combines the shards of slurm_array.sbatch into the files one process writes.
# Submit after the array:  sbatch --dependency=afterok:<array job id> scripts/cluster/slurm_merge.sbatch
#SBATCH --job-name=usvbench-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
set -euo pipefail
USVBENCH=${USVBENCH:-usvbench}
OUT=${OUT:-results/paper_straight_mc}
"$USVBENCH" merge "$OUT"/shard_* --out "$OUT/merged"
