#!/bin/bash
# `otaform sweep` as a Slurm job array (docs/theory.md, "Sweeps on a cluster"): task I of the
# array runs shard I/N of the sweep (SLURM_ARRAY_TASK_ID names I; the array must count from 0),
# each into its own folder on a file system every node sees; a job that depends on the array
# merges them:
#   sbatch docs/slurm/sweep.sbatch
#   sbatch --dependency=afterok:<array job id> --wrap \
#       'otaform sweep merge out/sweep-mu-T/shard-* --out out/sweep-mu-T/all'
#SBATCH --job-name=otaform-sweep
#SBATCH --array=0-7
#SBATCH --cpus-per-task=2
#SBATCH --time=01:00:00
set -euo pipefail
exec otaform sweep scenarios/sweep-mu-T.json --shard SLURM_ARRAY_TASK_ID/8 \
  --threads "${SLURM_CPUS_PER_TASK:-2}" --out "out/sweep-mu-T/shard-${SLURM_ARRAY_TASK_ID}" --no-plots
