#!/bin/bash
# A hush sweep as one Slurm job: 4 nodes, one MPI rank per node, each rank
# running as many sweep jobs at a time as its node has cores (--threads).
# Submit from the directory that holds the sweep file:
#   sbatch --export=ALL,SWEEP=sweeps/beta_and_link.yaml cluster/examples/sweep.sbatch
# Resubmit the same command after a time-out or a node failure: the complete
# jobs are kept, the others run again.
#SBATCH --job-name=hush-sweep
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=32
#SBATCH --time=04:00:00
#SBATCH --output=hush-sweep-%j.log
set -euo pipefail

: "${SWEEP:?set SWEEP to the sweep file, e.g. --export=ALL,SWEEP=sweeps/beta_and_link.yaml}"
# hush's build (the same commit on every node: it is part of each job's key).
HUSH=${HUSH:-$HOME/hush/build/app/hush}
# The output directory: on the file system every node shares (home or scratch).
OUT=${OUT:-$PWD/runs/sweep-$(basename "$SWEEP" .yaml)}
# Slip calibrations are cached per user; on a shared cache every node reuses them.
export HUSH_CACHE_DIR=${HUSH_CACHE_DIR:-$HOME/.cache/hush}

# Plan first: bad files stop here, before any node time is spent.
"$HUSH" sweep "$SWEEP" --out "$OUT" --dry-run
# Open MPI under Slurm: srun with PMIx (or: mpirun --map-by ppr:1:node "$HUSH" ...).
srun --mpi=pmix "$HUSH" sweep "$SWEEP" --out "$OUT" --threads "$SLURM_CPUS_PER_TASK"
