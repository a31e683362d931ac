#!/usr/bin/env bash
# The whole suite a second time under AddressSanitizer + UndefinedBehaviorSanitizer (with
# LeakSanitizer) in its own build directory, build-asan: clang with -DBIPED_FUZZ=ON, which compiles
# and links every target with -fsanitize=address,undefined (UBSan findings fatal), -O1 -g, no
# NDEBUG, and libFuzzer's coverage instrumentation, so that the same build also holds the fuzz
# targets scripts/fuzz.sh runs: one sanitizer build for both keeps `.ci/run` inside its budget
# (tests/sanitizers/README.md). Called by scripts/test.sh.
#   scripts/sanitize.sh                            # configure, build, ctest in build-asan
#   scripts/sanitize.sh --build-only [TARGET...]   # configure and build (all, or the targets) only
# Tests whose labels tests/sanitizers/excluded_labels.txt lists are left out (ctest -LE; they run in
# the plain suite); the list is printed.
set -euo pipefail
cd "$(dirname "$0")/.."
build_only=false
if [ "${1:-}" = "--build-only" ]; then build_only=true; shift; fi
targets=("$@")
command -v clang++ >/dev/null || { echo "sanitize: clang++ is not installed (scripts/install-deps.sh installs clang)" >&2; exit 1; }
start=$(date +%s)
cmake -S . -B build-asan -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug -DBIPED_FUZZ=ON -DBIPED_BENCHMARKS=OFF \
  > build-asan.log 2>&1 || { cat build-asan.log; exit 1; }
target_args=()
((${#targets[@]} == 0)) || target_args=(--target "${targets[@]}")
cmake --build build-asan -j"$(nproc)" "${target_args[@]}" >> build-asan.log 2>&1 || { tail -n 80 build-asan.log; exit 1; }
built=$(date +%s)
echo "sanitize: build-asan built${targets:+ (${targets[*]})} in $((built - start)) s (log in build-asan.log)"
$build_only && exit 0
source tests/sanitizers/sanitizer_env.sh
# Left out: whole labels (excluded_labels.txt, ctest -LE) and single tests by exact name
# (excluded_tests.txt, turned into an anchored, escaped ctest -E regex); why: tests/sanitizers/README.md.
labels=$(grep -v '^#' tests/sanitizers/excluded_labels.txt | sed '/^ *$/d' | paste -sd '|' -)
names=$(grep -v '^#' tests/sanitizers/excluded_tests.txt | sed '/^ *$/d' | sed 's/[][\\.^$*+?(){}|]/\\&/g; s/^/^/; s/$/$/' | paste -sd '|' -)
filter=()
[ -z "$labels" ] || filter+=(-LE "$labels")
[ -z "$names" ] || filter+=(-E "$names")
if ((${#filter[@]})); then
  all=$(ctest --test-dir build-asan -N | grep -cE '^ *Test +#')
  kept=$(ctest --test-dir build-asan -N "${filter[@]}" | grep -cE '^ *Test +#')
  echo "sanitize: $((all - kept)) of $all tests left out under ASan (labels: ${labels:-none}; by name: excluded_tests.txt; why: tests/sanitizers/README.md)"
fi
ctest --test-dir build-asan --output-on-failure -j"$(nproc)" "${filter[@]}"
echo "sanitize: suite passed under ASan + UBSan in $(($(date +%s) - built)) s"
