#!/bin/bash
# A Slurm job array over one `blendmap batch`: array task K runs shard K of the array's size, so every take is
# solved by exactly one task (takes sorted by output name, every N-th). Submit with the batch's arguments, then merge:
#
#   sbatch --array=0-15 scripts/slurm/batch.sbatch --manifest takes.csv --out results/
#   blendmap batch --merge results/          # after the array has finished: results/summary.csv and summary.md
#
# (`--array=0-15` is 16 tasks; `sbatch --dependency=afterany:<job id> --wrap 'blendmap batch --merge results/'`
# merges as soon as it ends.) Paths are relative to the submission folder (sbatch runs there). $BLENDMAP names the
# blendmap binary when it is not on the PATH. A task that fails can be rerun alone (`sbatch --array=7 ...`): its
# finished takes are skipped. Each task's log is blendmap-batch-<job>_<task>.out.
#SBATCH --job-name=blendmap-batch
#SBATCH --output=blendmap-batch-%A_%a.out
#SBATCH --cpus-per-task=1
set -euo pipefail
if [ -z "${SLURM_ARRAY_TASK_ID:-}" ] || [ -z "${SLURM_ARRAY_TASK_COUNT:-}" ]; then
  echo "batch.sbatch: not a job array task; submit with sbatch --array=0-<N-1> $0 <blendmap batch arguments>" >&2
  exit 2
fi
# Shard index from 0 whatever the array's first index (--array=1-16 works as well as 0-15).
index=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-0}))
exec "${BLENDMAP:-blendmap}" batch --threads "${SLURM_CPUS_PER_TASK:-1}" "$@" --shard "${index}/${SLURM_ARRAY_TASK_COUNT}"
