#!/usr/bin/env bash
# Fuzzes the parsers (tests/fuzz/README.md): builds the libFuzzer targets with clang in build-fuzz
# (ASan + UBSan, coverage), then runs each for a fixed number of executions, seeded with the
# shipped files, and fails on any crash, sanitizer report, leak or timeout; the input that did it
# is left in build-fuzz/artifacts/<target>/ (add it to tests/fuzz/regressions/<target>/ once fixed).
#   scripts/fuzz.sh                  # every target, FUZZ_RUNS executions each (default below)
#   FUZZ_RUNS=100000 scripts/fuzz.sh robot sweep
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${FUZZ_RUNS:-}
targets=("$@")
((${#targets[@]})) || targets=(robot scenario sweep gains cli_values)
# Executions per target: chosen so that all five take a few minutes on 2 cores (measured: README).
declare -A default_runs=([robot]=30000 [scenario]=10000 [sweep]=600 [gains]=10000 [cli_values]=30000)
command -v clang++ >/dev/null || { echo "fuzz: clang++ is not installed (scripts/install-deps.sh installs clang)" >&2; exit 1; }
start=$(date +%s)
cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug -DBIPED_FUZZ=ON -DBIPED_BENCHMARKS=OFF \
  > build-fuzz.log 2>&1 || { cat build-fuzz.log; exit 1; }
cmake --build build-fuzz -j"$(nproc)" --target "${targets[@]/#/fuzz_}" >> build-fuzz.log 2>&1 || { tail -n 80 build-fuzz.log; exit 1; }
echo "fuzz: built in $(($(date +%s) - start)) s (log in build-fuzz.log)"
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:suppressions=$PWD/tests/sanitizers/asan.supp"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$PWD/tests/sanitizers/ubsan.supp"
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp"
failed=()
for t in "${targets[@]}"; do
  n=${runs:-${default_runs[$t]}}
  corpus=build-fuzz/corpus/$t artifacts=build-fuzz/artifacts/$t
  mkdir -p "$corpus" "$artifacts"
  # Seed directories are read as they are; a single seed file is copied into the corpus (libFuzzer takes directories).
  seeds=()
  while read -r s; do
    if [ -f "$s" ]; then cp "$s" "$corpus/"; elif [ -n "$s" ]; then seeds+=("$s"); fi
  done < "build-fuzz/fuzz/$t.seeds"
  t0=$(date +%s)
  # -timeout: one input slower than this is a finding (a hang); -rss_limit_mb: one that eats memory.
  if build-fuzz/tests/fuzz/fuzz_"$t" -runs="$n" -seed=1 -max_len=16384 -timeout=20 -rss_limit_mb=4096 \
       -artifact_prefix="$artifacts/" -print_final_stats=1 "$corpus" "${seeds[@]}" > "build-fuzz/fuzz_$t.log" 2>&1; then
    echo "fuzz: $t: $n executions, no finding ($(($(date +%s) - t0)) s; $(grep -h '^stat::number_of_executed_units' "build-fuzz/fuzz_$t.log" | awk '{print $2}') units run, corpus $(ls "$corpus" | wc -l) files)"
  else
    echo "fuzz: $t: FAILED after $(($(date +%s) - t0)) s; input in $artifacts/, log build-fuzz/fuzz_$t.log:" >&2
    grep -E 'ERROR|SUMMARY|runtime error|Test unit written|==[0-9]+==' "build-fuzz/fuzz_$t.log" | head -n 20 >&2
    failed+=("$t")
  fi
done
((${#failed[@]} == 0)) || { echo "fuzz: findings in ${failed[*]}" >&2; exit 1; }
echo "fuzz: all ${#targets[@]} targets passed in $(($(date +%s) - start)) s"
