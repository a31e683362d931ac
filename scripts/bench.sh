#!/usr/bin/env bash
# Builds and runs the benchmarks; figures go to docs/performance.md by hand, with this command.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
for b in build/tests/bench_*; do
  [ -x "$b" ] || continue
  "$b" --benchmark_min_time=0.5 "$@"
done
