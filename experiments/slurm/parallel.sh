#!/bin/bash
# The job array of sweep_array.sbatch on one machine with GNU parallel: N shards, J at a time,
# each into OUT/shard-i-of-N, then the same merge into OUT/results.jsonl. Rerunning resumes.
#   experiments/slurm/parallel.sh SWEEP_FILE OUT N [J (default: nproc)]
# (Debian: apt-get install parallel.) For one machine `biped sweep --jobs J` does the same in one
# process; this script is the shape of a cluster run, and works over ssh with parallel -S.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
if [ $# -lt 3 ] || [ $# -gt 4 ]; then
  echo "usage: $0 SWEEP_FILE OUT N [J]" >&2
  exit 2
fi
sweep=$1 out=$2 n=$3 j=${4:-$(nproc)}
if ! [[ $n =~ ^[1-9][0-9]*$ ]]; then
  echo "$0: N = '$n' must be a positive integer (the number of shards)" >&2
  exit 2
fi
command -v parallel >/dev/null || { echo "$0: GNU parallel is not installed (apt-get install parallel)" >&2; exit 2; }
biped=${BIPED:-$here/../../build/bin/biped}
"$biped" sweep "$sweep" --check >/dev/null
seq 1 "$n" | parallel --will-cite --halt now,fail=1 -j "$j" \
  "$biped" sweep "$sweep" --out "$out/shard-{}-of-$n" --shard "{}/$n" --quiet
shards=()
for i in $(seq 1 "$n"); do shards+=("$out/shard-$i-of-$n"); done
"$biped" sweep merge "${shards[@]}" --out "$out/results.jsonl"
