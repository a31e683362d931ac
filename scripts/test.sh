#!/usr/bin/env bash
# One command for every test (what CI runs: .ci/run): installs the dependencies, builds, runs the
# whole suite under ctest; then the suite again under ASan + UBSan + LSan (scripts/sanitize.sh, in
# build-asan) and the parsers' fuzz targets for a fixed number of executions each (scripts/fuzz.sh,
# the same build). Timings on 2 cores: tests/sanitizers/README.md.
#   scripts/test.sh            # plain suite, sanitizer suite, fuzzing
#   scripts/test.sh --plain    # the plain suite only
set -euo pipefail
cd "$(dirname "$0")/.."
plain_only=false
case "${1:-}" in
  "") ;;
  --plain) plain_only=true ;;
  *) echo "test.sh: unknown option '$1'; valid: --plain (the plain suite only)" >&2; exit 2 ;;
esac
start=$(date +%s)
scripts/install-deps.sh
scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)"
echo "test: plain suite passed ($(($(date +%s) - start)) s since the start)"
$plain_only && exit 0
scripts/sanitize.sh
echo "test: sanitizer suite passed ($(($(date +%s) - start)) s since the start)"
scripts/fuzz.sh
echo "test: every test passed: plain suite, sanitizer suite, fuzzing in $(($(date +%s) - start)) s"
