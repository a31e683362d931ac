#!/usr/bin/env bash
# Side-by-side speed of the closed loop against another build (for example a build of an earlier
# commit): runs both builds' bench_closed_loop in turn, ROUNDS times, and prints each benchmark's
# median CPU time per build and the median of the per-round ratios (this build / other).
# Interleaving keeps the ratio meaningful when the machine's speed drifts.
#   scripts/bench_against.sh OTHER_BUILD_DIR [ROUNDS] [FILTER]
set -euo pipefail
cd "$(dirname "$0")/.."
other="${1:?usage: scripts/bench_against.sh OTHER_BUILD_DIR [ROUNDS] [FILTER]}"
rounds="${2:-8}"
filter="${3:-closed_form}"
out="$(mktemp -d)"
for r in $(seq "$rounds"); do
  for side in this other; do
    dir=build; [ "$side" = other ] && dir="$other"
    "$dir/tests/bench_closed_loop" --benchmark_filter="$filter" --benchmark_min_time=0.5 --benchmark_format=csv \
      2>/dev/null | grep '^"closedLoop' | sed "s/^/$side,$r,/" >> "$out/all.csv"
  done
done
/usr/bin/python3 - "$out/all.csv" <<'PY'
import csv, statistics, sys
rows = list(csv.reader(open(sys.argv[1])))
cpu = {}  # (side, round, name) -> cpu time
for side, rnd, name, iterations, real, cpu_time, *_ in rows:
    cpu[(side, rnd, name)] = float(cpu_time)
names = sorted({k[2] for k in cpu})
rounds = sorted({k[1] for k in cpu})
print(f"{'benchmark':40s} {'this (ms)':>10s} {'other (ms)':>10s} {'ratio':>7s}  (median of {len(rounds)} rounds)")
for n in names:
    a = [cpu[("this", r, n)] for r in rounds if ("this", r, n) in cpu and ("other", r, n) in cpu]
    b = [cpu[("other", r, n)] for r in rounds if ("this", r, n) in cpu and ("other", r, n) in cpu]
    ratio = statistics.median(x / y for x, y in zip(a, b))
    print(f"{n:40s} {statistics.median(a):10.2f} {statistics.median(b):10.2f} {ratio:7.3f}")
PY
