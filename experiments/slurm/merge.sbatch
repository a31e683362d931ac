#!/bin/bash
# The job that runs after every array task succeeded (--dependency=afterok): joins the shards
# into OUT/results.jsonl and fails when a run is missing or two shards disagree.
#   sbatch --dependency=afterok:ARRAY_JOB_ID experiments/slurm/merge.sbatch BIPED OUT N
#SBATCH --job-name=biped-sweep-merge
#SBATCH --cpus-per-task=1
set -euo pipefail
if [ $# -ne 3 ]; then
  echo "usage: sbatch --dependency=afterok:JOB $0 BIPED OUT N" >&2
  exit 2
fi
biped=$1 out=$2 n=$3
shards=()
for i in $(seq 1 "$n"); do shards+=("$out/shard-$i-of-$n"); done
exec "$biped" sweep merge "${shards[@]}" --out "$out/results.jsonl"
