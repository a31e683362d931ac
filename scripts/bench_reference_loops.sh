#!/usr/bin/env bash
# The engine's closed loop against the direct loops on its kernels and the MuJoCo loop
# (tests/benchmarks/bench_reference_loops.cpp): every benchmark REPETITIONS times (default 60)
# for 0.1 s each, in random interleaved order (one thread, CPU time), so that each spans the
# machine's slow and fast minutes alike; prints each loop's median, upper quartile and best
# real-time factor and the ratios of each. Figures go to docs/performance.md by hand, with this
# command and its load average.
#   scripts/bench_reference_loops.sh [REPETITIONS]
set -euo pipefail
cd "$(dirname "$0")/.."
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
build/tests/bench_reference_loops --benchmark_repetitions="${1:-60}" --benchmark_enable_random_interleaving=true \
  --benchmark_min_time=0.1 --benchmark_format=json 2>/dev/null | /usr/bin/python3 -c '
import collections, json, statistics, sys
rates, difference = collections.defaultdict(list), {}
for b in json.load(sys.stdin)["benchmarks"]:
    if b.get("run_type") == "iteration":
        rates[b["run_name"]].append(b["real_time_factor"])
        if "final_q_difference" in b: difference[b["run_name"]] = b["final_q_difference"]
def stats(v):
    s = sorted(v)
    return statistics.median(s), s[int(0.75 * len(s))], s[-1]
for name, v in rates.items():
    median, upper, best = stats(v)
    extra = f", final q difference {difference[name]:.1e} rad" if name in difference else ""
    print(f"{name}: real-time factor median {median:.1f}, upper quartile {upper:.1f}, best {best:.1f} ({len(v)} runs){extra}")
def ratio(label, a, b):
    (ma, ua, ba), (mb, ub, bb) = stats(rates[a]), stats(rates[b])
    print(f"{label}: {ma / mb:.2f} (medians), {ua / ub:.2f} (upper quartiles), {ba / bb:.2f} (best)")
ratio("engine / direct with the CLI run\u2019s outputs, the same work", "engineLoop/ctc_nominal", "directLoop/with_outputs")
ratio("engine / direct, the motion alone", "engineLoop/ctc_nominal", "directLoop/motion_only")
ratio("engine without its time series / direct, the motion alone", "engineLoop/ctc_nominal_no_records", "directLoop/motion_only")
ratio("engine / MuJoCo", "engineLoop/ctc_nominal", "mujocoLoop")
ratio("the paper\u2019s IABC loop (uncertain plant) / MuJoCo", "engineLoop/iabc_paper", "mujocoLoop")
'
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
