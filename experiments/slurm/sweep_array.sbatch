#!/bin/bash
# One task of a Slurm job array running a sweep shard: task i of --array=1-N runs
# `biped sweep --shard i/N` into OUT/shard-i-of-N. Submitted by submit.sh; by hand:
#   sbatch --array=1-N experiments/slurm/sweep_array.sbatch BIPED SWEEP_FILE OUT N
# A requeued or resubmitted task resumes: the shard's finished runs are skipped.
#SBATCH --job-name=biped-sweep
#SBATCH --cpus-per-task=1
set -euo pipefail
if [ $# -ne 4 ]; then
  echo "usage: sbatch --array=1-N $0 BIPED SWEEP_FILE OUT N" >&2
  exit 2
fi
biped=$1 sweep=$2 out=$3 n=$4
i=${SLURM_ARRAY_TASK_ID:?"not an array task: submit with sbatch --array=1-$n"}
if ! [[ $i =~ ^[0-9]+$ ]] || [ "$i" -lt 1 ] || [ "$i" -gt "$n" ]; then
  echo "array task id $i is outside 1..$n: submit with --array=1-$n" >&2
  exit 2
fi
exec "$biped" sweep "$sweep" --out "$out/shard-$i-of-$n" --shard "$i/$n" --jobs "${SLURM_CPUS_PER_TASK:-1}" --quiet
