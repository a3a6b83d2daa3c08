#!/usr/bin/env bash
# Simulations per second of `tetrabot evolve --mpi` for 1, 2 and 3 ranks (one
# thread each; rank 0 runs the algorithm, the others evaluate), against one
# process with one thread. A GA of population 40 over 20 generations of 7.5 s
# episodes; the rate is read from timing.csv (whole run, start-up included).
# Usage: bench/mpi_scaling.sh [build/tetrabot]
set -euo pipefail
cli=$(realpath "${1:-build/tetrabot}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=yes
cat > "$work/bench.yaml" <<'YAML'
format: tetrabot-evolve
version: 1
extends: default
ga:
  population: 40
  survivors: 20
stop:
  max_generations: 20
YAML
rate() { tail -n 1 "$1/timing.csv" | cut -d, -f3; }
"$cli" evolve --config "$work/bench.yaml" --out "$work/single" --threads 1 --quiet >/dev/null
echo "single process, 1 thread: $(rate "$work/single") simulations/s"
for n in 1 2 3; do
  mpirun -np "$n" "$cli" evolve --config "$work/bench.yaml" --out "$work/np$n" --mpi --threads 1 \
    --quiet >/dev/null
  cmp -s "$work/np$n/history.csv" "$work/single/history.csv" || { echo "np $n: history differs"; exit 1; }
  echo "mpirun -np $n, 1 thread per rank: $(rate "$work/np$n") simulations/s (history identical)"
done
