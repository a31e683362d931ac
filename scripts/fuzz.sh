#!/usr/bin/env bash
# Fuzzes the parsers (tests/fuzz/README.md): builds the libFuzzer targets in build-asan, the
# sanitizer build (clang, ASan + UBSan, coverage: scripts/sanitize.sh --build-only), then runs each
# for a fixed number of executions, seeded with the shipped files, and fails on any crash, sanitizer
# report, leak or timeout; the input that did it is left in build-asan/artifacts/<target>/ (add it
# to tests/fuzz/regressions/<target>/ once fixed). Called by scripts/test.sh after the ASan suite.
#   scripts/fuzz.sh                  # every target, FUZZ_RUNS executions each (default below)
#   FUZZ_RUNS=100000 scripts/fuzz.sh robot sweep
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${FUZZ_RUNS:-}
targets=("$@")
((${#targets[@]})) || targets=(robot scenario sweep gains cli_values)
# Executions per target: chosen so that all five take a few minutes on 2 cores (measured: README).
declare -A default_runs=([robot]=30000 [scenario]=10000 [sweep]=300 [gains]=10000 [cli_values]=30000)
start=$(date +%s)
scripts/sanitize.sh --build-only "${targets[@]/#/fuzz_}"
source tests/sanitizers/sanitizer_env.sh
failed=()
for t in "${targets[@]}"; do
  n=${runs:-${default_runs[$t]}}
  corpus=build-asan/corpus/$t artifacts=build-asan/artifacts/$t
  mkdir -p "$corpus" "$artifacts"
  # Seed directories are read as they are; a single seed file is copied into the corpus (libFuzzer takes directories).
  seeds=()
  while read -r s; do
    if [ -f "$s" ]; then cp "$s" "$corpus/"; elif [ -n "$s" ]; then seeds+=("$s"); fi
  done < "build-asan/fuzz/$t.seeds"
  t0=$(date +%s)
  # -timeout: one input slower than this is a finding (a hang); -rss_limit_mb: one that eats memory.
  if build-asan/tests/fuzz/fuzz_"$t" -runs="$n" -seed=1 -max_len=16384 -timeout=20 -rss_limit_mb=4096 \
       -artifact_prefix="$artifacts/" -print_final_stats=1 "$corpus" "${seeds[@]}" > "build-asan/fuzz_$t.log" 2>&1; then
    echo "fuzz: $t: $n executions, no finding ($(($(date +%s) - t0)) s; $(grep -h '^stat::number_of_executed_units' "build-asan/fuzz_$t.log" | awk '{print $2}') units run, corpus $(ls "$corpus" | wc -l) files)"
  else
    echo "fuzz: $t: FAILED after $(($(date +%s) - t0)) s; input in $artifacts/, log build-asan/fuzz_$t.log:" >&2
    grep -E 'ERROR|SUMMARY|runtime error|Test unit written|==[0-9]+==' "build-asan/fuzz_$t.log" | head -n 20 >&2 || true
    failed+=("$t")
  fi
done
((${#failed[@]} == 0)) || { echo "fuzz: findings in ${failed[*]}" >&2; exit 1; }
echo "fuzz: all ${#targets[@]} targets passed in $(($(date +%s) - start)) s"
