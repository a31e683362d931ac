#!/usr/bin/env bash
# Sweep throughput with 1 and 2 workers (runs per second, wall clock), on
# experiments/sweeps/throughput.toml unless another sweep file is given. Figures go to
# docs/performance.md by hand, with this command and the load average it prints.
#   scripts/bench_sweep.sh [SWEEP_FILE]
set -euo pipefail
cd "$(dirname "$0")/.."
sweep=${1:-experiments/sweeps/throughput.toml}
biped=build/bin/biped
runs=$("$biped" sweep "$sweep" --check | head -1 | sed -E 's/.*valid, ([0-9]+) runs.*/\1/')
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "sweep $sweep: $runs runs; load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
declare -A rate
for jobs in 1 2; do
  t0=$(date +%s.%N)
  "$biped" sweep "$sweep" --out "$tmp/j$jobs" --jobs "$jobs" --quiet 2>/dev/null
  t1=$(date +%s.%N)
  rate[$jobs]=$(echo "$runs / ($t1 - $t0)" | bc -l)
  printf "jobs %d: %.1f s, %.2f runs/s\n" "$jobs" "$(echo "$t1 - $t0" | bc -l)" "${rate[$jobs]}"
done
printf "scaling 2 vs 1 workers: %.2fx; load average after: %s\n" "$(echo "${rate[2]} / ${rate[1]}" | bc -l)" \
  "$(cut -d' ' -f1-3 /proc/loadavg)"
