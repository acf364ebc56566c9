#!/bin/bash
# A study as a SLURM job array: array task I of N runs shard I/N of $STUDY into its own database
# on the node's local disk ($TMPDIR), then copies it to $SHARDS, a folder every node sees.
#   STUDY=studies/gel_straight.yaml SHARDS=/project/results sbatch cluster/slurm_array.sh
#   # after the array has finished:
#   needlesteer merge results/gel_straight.sqlite /project/results/shard_*.sqlite
# The array must be 0-(N-1); sbatch options override the lines below (--array=0-3, ...).
#SBATCH --array=0-15
#SBATCH --cpus-per-task=8
set -euo pipefail
STUDY=${STUDY:-studies/gel_straight.yaml}
SHARDS=${SHARDS:-/project/results}
db="${TMPDIR:-/tmp}/shard_$SLURM_ARRAY_TASK_ID.sqlite"
needlesteer study "$STUDY" --threads "$SLURM_CPUS_PER_TASK" --quiet \
    --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" --db "$db"
cp "$db" "$SHARDS/"
