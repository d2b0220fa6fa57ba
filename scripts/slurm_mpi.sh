#!/usr/bin/env bash
# A suite over MPI under Slurm: one coordinator (rank 0, the only writer of RESULTS) and
# the other tasks as workers, one unit at a time each.
#   sbatch -n 33 scripts/slurm_mpi.sh experiments/seed_reproduction.toml results/full
# (33 tasks: 32 workers and the coordinator, which mostly waits.) If the job ends early
# (a node died, the time limit), submit the same line again: it resumes, keeping every
# finished run. With one task per node and J cores each: sbatch -N 8 --ntasks-per-node=1
# --cpus-per-task=J, and PEGLAB_JOBS=J.
#SBATCH --job-name=peglab-mpi
set -euo pipefail
suite="$1"
results="$2"
peglab="${PEGLAB:-build/cli/peglab}"
resume=()
[ -e "$results/results.sqlite" ] && resume=(--resume)
exec srun "$peglab" suite "$suite" --out "$results" --jobs "${PEGLAB_JOBS:-1}" "${resume[@]}"
