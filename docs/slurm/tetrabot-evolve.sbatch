#!/bin/bash
# A sample Slurm batch script: one evolution over 4 nodes, one MPI rank per
# node with 16 threads each (rank 0 runs the algorithm and writes the run
# directory, so give it a node of its own or accept that it mostly sleeps).
# Resubmit with --resume after a failure or a time limit: the run continues
# from its last checkpoint, with any number of ranks, to the identical result.
#SBATCH --job-name=tetrabot-evolve
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=16
#SBATCH --time=24:00:00
#SBATCH --output=tetrabot-%j.log
set -euo pipefail
RUN=${RUN:-runs/cluster-n8}
if [ -f "$RUN/checkpoint.json" ]; then
  ARGS=(--resume "$RUN")
else
  ARGS=(--out "$RUN" --sines 8 --max-generations 0)
fi
srun --mpi=pmix build/tetrabot evolve "${ARGS[@]}" --mpi --threads "$SLURM_CPUS_PER_TASK"
