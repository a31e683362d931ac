#!/usr/bin/env bash
# `pip install --no-build-isolation .` from the source tree (setup.py), as docs/python.md says,
# into a scratch prefix, reusing this build (BIPED_CMAKE_BUILD_DIR): the module, its stubs and its
# data land there, the module imported from outside the tree finds that data and runs a walk, and
# the source tree is left as it was (setuptools' files go to build/setuptools).
# Usage: pip_test.sh SOURCE_DIR BUILD_DIR WORK_DIR
set -euo pipefail
source_dir=$1 build=$2 work=$3
fail() { echo "pip_test: $*" >&2; exit 1; }
rm -rf "$work"
mkdir -p "$work"
before=$(cd "$source_dir" && ls -A)
BIPED_CMAKE_BUILD_DIR="$build" /usr/bin/python3 -m pip install --no-build-isolation --no-deps --no-index \
  --prefix "$work/prefix" "$source_dir" > "$work/pip.log" 2>&1 || { cat "$work/pip.log"; fail "pip install failed"; }
# Debian's pip puts a prefix's packages in local/lib/python3.X/dist-packages, others in lib/python3.X/site-packages.
site=$(find "$work/prefix" -maxdepth 5 -type d \( -name dist-packages -o -name site-packages \) | head -1)
[ -n "$site" ] || fail "no site-packages folder under $work/prefix"
[ -f "$site/biped.pyi" ] || fail "the type stubs are not installed beside the module"
ls "$site"/biped.cpython-*.so > /dev/null || fail "the module is not installed in $site"
[ "$(cd "$source_dir" && ls -A)" = "$before" ] || fail "pip install left files in the source tree: $(cd "$source_dir" && ls -A)"
cd "$work"
PYTHONPATH="$site" /usr/bin/python3 - "$site" <<'PY' || fail "the pip-installed module does not run from its own data"
import os, sys
import biped
site = sys.argv[1]
assert biped.__file__.startswith(site), biped.__file__
data = biped.data_directory()
assert os.path.isdir(os.path.join(data, "biped", "robots")) and data.startswith(os.path.dirname(os.path.dirname(os.path.dirname(site)))), data
run = biped.simulate("rabbit_walk", {"gait.steps": 2}, controller="ctc")
assert run.status == "ok" and run.summary["steps_completed"] == 2, run
print("pip install: module", biped.__file__, "data", data, "walk", run.status)
PY
