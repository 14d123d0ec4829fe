#!/bin/bash
# One usvbench-mpi job over the allocation: srun starts one rank per task, each
# with --cpus-per-task OpenMP threads. Submit (docs/cluster.md):
#   sbatch --export=ALL,USVBENCH_MPI=$PWD/build/usvbench-mpi,SWEEP=sweeps/paper_straight_mc.json,OUT=results/mc \
#     scripts/cluster/slurm_mpi.sbatch
# --mpi=pmix: the plug-in through which Debian's Open MPI starts under srun; a
# site's MpiDefault is often none (`srun --mpi=list` shows what it offers).
# --resume: a requeued or resubmitted job finishes the sweep.
#SBATCH --job-name=usvbench-mpi
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=32
#SBATCH --time=02:00:00
#SBATCH --open-mode=append
set -euo pipefail
USVBENCH_MPI=${USVBENCH_MPI:-usvbench-mpi}
SWEEP=${SWEEP:-sweeps/paper_straight_mc.json}
OUT=${OUT:-results/paper_straight_mc}
srun --mpi=pmix "$USVBENCH_MPI" montecarlo "$SWEEP" --out "$OUT" --resume --threads "${SLURM_CPUS_PER_TASK:-1}"
