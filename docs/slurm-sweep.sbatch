#!/usr/bin/env bash
# Run a sweep as a Slurm job array, one shard per array task, then merge:
#   sbatch --array=0-15 docs/slurm-sweep.sbatch scenes/sweeps/paper-table5-loads.toml
#   ahcsim merge scenes/sweeps/paper-table5-loads.toml shards/*/ --out merged
# Each task runs the deterministic slice K/N of the sweep (K = task + 1, N = array
# size) into shards/<task>/; shards can be re-submitted with --resume after a
# failure. The same works with any batch scheduler that gives each task an index.
# `ahcsim` must be on PATH on the compute nodes (cargo install --path .).
# The log of each task goes to the submission folder: Slurm opens it before the
# script runs, so it cannot be in a folder the script makes (shards/ would need to
# exist before sbatch; every task then fails with "Could not open stdout file").
#SBATCH --job-name=ahcsim-sweep
#SBATCH --cpus-per-task=2
#SBATCH --time=04:00:00
#SBATCH --output=%x-%A_%a.log
set -euo pipefail
sweep=${1:?usage: sbatch --array=0-N docs/slurm-sweep.sbatch SWEEP.toml}
n=${SLURM_ARRAY_TASK_COUNT:?run as a job array}
# Shard K of N is task K - 1: the array must be 0..N-1 (--array=0-15, not 1-16).
if [ "${SLURM_ARRAY_TASK_MIN:-0}" != 0 ] || [ "${SLURM_ARRAY_TASK_MAX:-}" != $((n - 1)) ]; then
  echo "error: --array must be 0-$((n - 1)) (0 to tasks - 1, every index)" >&2
  exit 2
fi
k=$((SLURM_ARRAY_TASK_ID + 1))
mkdir -p shards
ahcsim sweep "$sweep" --out "shards/$SLURM_ARRAY_TASK_ID" --shard "$k/$n" --resume \
  --threads "${SLURM_CPUS_PER_TASK:-1}"
