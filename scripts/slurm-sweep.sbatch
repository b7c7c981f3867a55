#!/usr/bin/env bash
# One shard of an mtpsim sweep as a Slurm array task: submit the sweep as N tasks with
#   sbatch --array=0-$((N - 1)) scripts/slurm-sweep.sbatch MTPSIM CONFIG N OUT
# Task K runs `MTPSIM sweep CONFIG --shard K/N -o OUT/shardK` ($SLURM_ARRAY_TASK_ID is K); when all are
# done, `MTPSIM merge OUT/sweep.sqlite OUT/shard*/sweep.sqlite --csv OUT/sweep.csv` gathers them. Each
# task runs one point at a time (-j 1: Slurm places the tasks on the cores); a task killed and
# resubmitted resumes its shard. The paths must be the same on every node (a shared file system).
#SBATCH --job-name=mtpsim-sweep
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
set -euo pipefail
[ $# -eq 4 ] || { echo "usage: sbatch --array=0-(N-1) $0 MTPSIM CONFIG N OUT" >&2; exit 2; }
mtpsim=$1 config=$2 shards=$3 out=$4
: "${SLURM_ARRAY_TASK_ID:?run as an array task: sbatch --array=0-$((shards - 1))}"
mkdir -p "$out"
exec "$mtpsim" sweep "$config" -q -j 1 --shard "$SLURM_ARRAY_TASK_ID/$shards" -o "$out/shard$SLURM_ARRAY_TASK_ID"
