#!/bin/bash
# One shard of an experiment sweep per Slurm array task. Submitted by scripts/slurm/submit.sh
# (see scripts/slurm/README.md); by hand:
#   sbatch --array=1-N scripts/slurm/sweep.sbatch CONFIG RUNS
# `reefmap run --shard i/N` counts shards from 1, so an array 1-N maps task i to shard i; an
# array starting elsewhere (0-3, 5-8) is shifted by SLURM_ARRAY_TASK_MIN. All shards write to
# the one runs folder RUNS (and share its dataset cache, runs/.cache/).
#SBATCH --job-name=reefmap-sweep
#SBATCH --cpus-per-task=2
#SBATCH --output=slurm-%x-%A_%a.out
set -euo pipefail

if [ $# -lt 2 ] || [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "usage: sbatch --array=1-N sweep.sbatch CONFIG RUNS (an array job)" >&2
  exit 2
fi
config=$1
runs=$2
reefmap=${REEFMAP:-reefmap}
shard=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-1} + 1))
count=${SLURM_ARRAY_TASK_COUNT:?not an array job}
# The cores Slurm gave this task, not the node's; idle OpenMP threads must not spin on them.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
echo "task $SLURM_ARRAY_TASK_ID on $(hostname): reefmap run $config --shard $shard/$count --jobs ${SLURM_CPUS_PER_TASK:-1}"
exec "$reefmap" run "$config" --shard "$shard/$count" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --runs "$runs" --quiet
