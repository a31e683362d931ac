#!/usr/bin/env bash
# One command for every test: installs dependencies, builds, runs the whole suite under ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)"
