#!/bin/bash
# A design search (`edrill design`) as a SLURM job array of 8 tasks: each task runs one shard.
# edrill reads the shard from SLURM_ARRAY_TASK_ID (minus SLURM_ARRAY_TASK_MIN) and the number of
# shards from SLURM_ARRAY_TASK_COUNT, and keeps results/design-IIII-of-0008.json; then
#   edrill design design.toml --merge results
# reports the whole search.
#   sbatch docs/cluster/design.slurm design.toml
#SBATCH --job-name=edrill-design
#SBATCH --array=1-8
#SBATCH --cpus-per-task=1
#SBATCH --mem=1G
#SBATCH --time=01:00:00
#SBATCH --output=edrill-design-%A_%a.log
set -euo pipefail
edrill design "${1:-design.toml}" --out results --quiet
