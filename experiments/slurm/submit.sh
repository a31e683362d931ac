#!/bin/bash
# Submits a sweep to Slurm: a job array of N shards, then a merge job that waits for all of them
# (afterok). Prints "ARRAY_JOB_ID MERGE_JOB_ID". Extra arguments go to both sbatch calls
# (e.g. --partition=short --time=02:00:00).
#   experiments/slurm/submit.sh SWEEP_FILE OUT N [sbatch options...]
# BIPED (default: build/bin/biped of this checkout) must be reachable from the compute nodes, and
# OUT on a file system they share. The merged rows end up in OUT/results.jsonl.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
if [ $# -lt 3 ]; then
  echo "usage: $0 SWEEP_FILE OUT N [sbatch options...]" >&2
  exit 2
fi
sweep=$(realpath "$1") out=$(realpath -m "$2") n=$3
shift 3
if ! [[ $n =~ ^[1-9][0-9]*$ ]]; then
  echo "$0: N = '$n' must be a positive integer (the number of shards)" >&2
  exit 2
fi
biped=$(realpath "${BIPED:-$here/../../build/bin/biped}")
# Validate the sweep file here, before anything is queued (exit 2 with the error otherwise).
"$biped" sweep "$sweep" --check >/dev/null
mkdir -p "$out/logs"
array=$(sbatch --parsable --array="1-$n" --output="$out/logs/shard-%a.out" "$@" \
  "$here/sweep_array.sbatch" "$biped" "$sweep" "$out" "$n")
array=${array%%;*}
# A failed shard cancels the merge instead of leaving it pending forever; resubmit that shard
# (it resumes) and rerun merge.sbatch.
merge=$(sbatch --parsable --dependency="afterok:$array" --kill-on-invalid-dep=yes --output="$out/logs/merge.out" "$@" \
  "$here/merge.sbatch" "$biped" "$out" "$n")
echo "$array ${merge%%;*}"
