#!/bin/bash
# One array task = one shard of an rrbench command (docs/cluster.md):
#   sbatch --array=0-7 scripts/rrbench-shard.sbatch generate --preset full --out /shared/full
#   sbatch --array=0-7 scripts/rrbench-shard.sbatch track --bench /shared/full --tracker rrtrack --out /shared/rr
#   sbatch --array=0-7 scripts/rrbench-shard.sbatch eval --bench /shared/full --results /shared/rr --out /shared/ev
# then the same command with --merge (scripts/slurm-pipeline chains all six with afterok).
# A task that fails or is requeued is rerun by the same command and resumes. Set RRBENCH to the
# program's path when rrbench is not on PATH.
#SBATCH --job-name=rrbench-shard
#SBATCH --cpus-per-task=1
#SBATCH --requeue
#SBATCH --output=rrbench-%A_%a.log
set -euo pipefail
stage=$1
shift
shard="${SLURM_ARRAY_TASK_ID:?submit with sbatch --array=0-N}/${SLURM_ARRAY_TASK_COUNT}"
jobs=()
# generate and track run --jobs videos or episodes at once; eval's error stage is one thread.
[[ $stage == generate || $stage == track ]] && jobs=(--jobs "${SLURM_CPUS_PER_TASK:-1}")
exec nice -n "${RRBENCH_NICE:-0}" "${RRBENCH:-rrbench}" "$stage" "$@" --shard "$shard" "${jobs[@]}"
