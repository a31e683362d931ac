#!/usr/bin/env bash
# The engine's closed loop against the direct loop on its kernels and the MuJoCo loop
# (tests/benchmarks/bench_reference_loops.cpp): ROUNDS interleaved rounds (default 5), each
# benchmark once per round (one thread, CPU time); prints every round's real-time factors and the median
# ratios. Figures go to docs/performance.md by hand, with this command and its load average.
#   scripts/bench_reference_loops.sh [ROUNDS]
set -euo pipefail
cd "$(dirname "$0")/.."
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
/usr/bin/python3 - "${1:-5}" <<'PY'
import collections, json, statistics, subprocess, sys
rates = collections.defaultdict(list)
for round_ in range(1, int(sys.argv[1]) + 1):
    out = subprocess.run(["build/tests/bench_reference_loops", "--benchmark_min_time=1",
                          "--benchmark_format=json"], capture_output=True, text=True, check=True).stdout
    for b in json.loads(out)["benchmarks"]:
        rates[b["name"]].append(b["real_time_factor"])
        extra = f", final q difference {b['final_q_difference']:.1e} rad" if "final_q_difference" in b else ""
        print(f"round {round_}: {b['name']}: real-time factor {b['real_time_factor']:.1f}{extra}")
median = {name: statistics.median(v) for name, v in rates.items()}
for name, v in median.items():
    print(f"median {name}: {v:.1f}")
same, paper = median["engineLoop/ctc_nominal"], median["engineLoop/iabc_paper"]
print(f"engine / direct, the same work: {same / median['directLoop']:.2f}")
print(f"engine without its time series / direct: {median['engineLoop/ctc_nominal_no_records'] / median['directLoop']:.2f}")
print(f"engine / MuJoCo, the same work: {same / median['mujocoLoop']:.2f}")
print(f"the paper's IABC loop (uncertain plant) / MuJoCo: {paper / median['mujocoLoop']:.2f}")
PY
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
