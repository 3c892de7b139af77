#!/bin/bash
# A volray batch as a Slurm job array: task I of N renders shard I+1 of N (a stable share
# of the views: `volray batch --help`). Submit from the manifest's folder:
#   sbatch volray_array.sbatch jobs.json               # the whole batch, 4 tasks
#   sbatch --array=2 volray_array.sbatch jobs.json --resume   # task 2 again, finishing it
# SHARDS must stay the array's size when one task is resubmitted alone.
#SBATCH --job-name=volray-batch
#SBATCH --array=0-3
#SBATCH --cpus-per-task=1
#SBATCH --output=volray-%A_%a.log
set -euo pipefail
SHARDS=${SHARDS:-4}
manifest=$1
shift
exec volray batch "$manifest" --shard $((SLURM_ARRAY_TASK_ID + 1))/"$SHARDS" --progress lines "$@"
