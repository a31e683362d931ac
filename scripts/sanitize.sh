#!/usr/bin/env bash
# The whole suite a second time under AddressSanitizer + UndefinedBehaviorSanitizer (with
# LeakSanitizer) in its own build directory, build-asan (-DBIPED_SANITIZE=address,undefined:
# -O1 -g, no NDEBUG, UBSan findings fatal). Not yet called by scripts/test.sh (tests/sanitizers/README.md):
#   scripts/sanitize.sh            # configure, build, ctest in build-asan
# Tests labelled in tests/sanitizers/README.md as too slow under ASan are excluded here with
# ctest -LE (they run in the plain suite); the list is printed.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DBIPED_SANITIZE=address,undefined -DBIPED_BENCHMARKS=OFF \
  > build-asan.log 2>&1 || { cat build-asan.log; exit 1; }
cmake --build build-asan -j"$(nproc)" >> build-asan.log 2>&1 || { tail -n 80 build-asan.log; exit 1; }
built=$(date +%s)
echo "sanitize: build-asan built in $((built - start)) s (log in build-asan.log)"
supp=$PWD/tests/sanitizers
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=0:detect_leaks=1:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=0:suppressions=$supp/asan.supp"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$supp/ubsan.supp"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
exclude=$(grep -v '^#' tests/sanitizers/excluded_labels.txt | tr -s ' \n' '|' | sed 's/^|//; s/|$//')
filter=()
if [ -n "$exclude" ]; then
  filter=(-LE "$exclude")
  echo "sanitize: excluded under ASan (ctest -LE '$exclude'; why: tests/sanitizers/README.md):"
  ctest --test-dir build-asan -N -L "$exclude" | grep -E '^ *Test +#' | sed 's/^/  /' || true
fi
ctest --test-dir build-asan --output-on-failure -j"$(nproc)" "${filter[@]}"
echo "sanitize: suite passed under ASan + UBSan in $(($(date +%s) - built)) s"
