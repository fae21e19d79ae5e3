#!/bin/bash
# A sweep as a SLURM job array of 8 tasks: each task runs one shard. edrill reads the shard from
# SLURM_ARRAY_TASK_ID (minus SLURM_ARRAY_TASK_MIN) and the number of shards from
# SLURM_ARRAY_TASK_COUNT, and writes results/sweep-IIII-of-0008.parquet; merge with merge.sql.
#   sbatch docs/cluster/sweep.slurm scenarios/sweep.toml
#SBATCH --job-name=edrill-sweep
#SBATCH --array=1-8
#SBATCH --cpus-per-task=4
#SBATCH --mem=2G
#SBATCH --time=01:00:00
#SBATCH --output=edrill-sweep-%A_%a.log
set -euo pipefail
export RAYON_NUM_THREADS="${SLURM_CPUS_PER_TASK:-1}"
edrill sweep "${1:-sweep.toml}" --out results --quiet
