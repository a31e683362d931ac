#!/usr/bin/env bash
# The installed package as a user meets it (issue 12; docs/installing.md):
#  1. `cmake --install` into a temporary prefix; the usual places (GNUInstallDirs) hold the program,
#     the data, the docs, the headers, the libraries and the CMake package;
#  2. the prefix is moved: the program finds its data relative to itself (`biped --version` names
#     the moved folder), never through a path fixed at build time;
#  3. the example plugin, copied from the installed docs, builds out of tree with
#     find_package(biped COMPONENTS plugin), and the installed program walks RABBIT with it;
#  4. the Python module, when built, imports from the moved prefix and reads the moved data;
#  5. a C++ program links the installed libraries (find_package(biped), biped::model) and agrees
#     with the installed `biped model` on the inertia matrix.
#   install_test.sh BUILD_DIR WORK_DIR
set -euo pipefail
build=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
fail() { echo "install test: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$work/prefix" > "$work/install.log" || { cat "$work/install.log"; fail "cmake --install failed"; }
for f in bin/biped share/biped/biped/robots/nine_link.toml share/biped/biped/robots/rabbit.toml \
         share/biped/controllers/gains/nine_link.toml share/biped/experiments/scenarios/paper.toml \
         share/biped/experiments/sweeps/uncertainty.toml share/biped/experiments/report/plot_reproduction.py \
         share/biped/gaits/periodic/rabbit.toml share/doc/biped/README.md share/doc/biped/installing.md \
         share/doc/biped/examples/example_pd/example_pd.cpp include/biped/controllers/plugin_api.hpp \
         include/biped/biped/dynamics/biped_dynamics.hpp lib/cmake/biped/bipedConfig.cmake \
         lib/cmake/biped/bipedConfigVersion.cmake lib/libbiped_model.a share/doc/biped/LICENSE share/doc/biped/copyright; do
  [ -e "$work/prefix/$f" ] || fail "cmake --install did not install $f"
done
echo "installed $(wc -l < "$build/install_manifest.txt") files"

mv "$work/prefix" "$work/moved"
prefix=$work/moved
cd "$work"  # not the source or build tree
version=$("$prefix/bin/biped" --version)
echo "$version"
expected_data=$(cd "$prefix/share/biped" && pwd -P)
[ "$(sed -n 2p <<< "$version")" = "data: $expected_data" ] || fail "the moved program does not read its data from $expected_data"

# The Python module, when the build has it: imported from the moved prefix, it reads the moved data.
if [ -n "$(ls "$prefix"/lib/python3/dist-packages/biped*.so 2>/dev/null)" ]; then
  PYTHONPATH="$prefix/lib/python3/dist-packages" /usr/bin/python3 -c "
import biped, sys
assert biped.__file__.startswith('$prefix/'), biped.__file__
assert biped.data_directory() == '$expected_data', biped.data_directory()
assert biped.Robot('rabbit').dof == 5
print('python module: data', biped.data_directory())" || fail "the installed Python module does not read the moved data"
  [ -f "$prefix/lib/python3/dist-packages/biped.pyi" ] || fail "the Python module's type stubs (biped.pyi) are not installed beside it"
fi

cp -r "$prefix/share/doc/biped/examples/example_pd" "$work/example_pd"
cmake -S "$work/example_pd" -B "$work/plugin-build" -DCMAKE_PREFIX_PATH="$prefix" > "$work/plugin.log" 2>&1 \
  || { cat "$work/plugin.log"; fail "configuring the example plugin against the installed package failed"; }
cmake --build "$work/plugin-build" >> "$work/plugin.log" 2>&1 || { cat "$work/plugin.log"; fail "building the example plugin failed"; }
# To a file, then grep: `biped list | grep -q` under pipefail fails whenever grep's early exit
# makes biped's remaining writes die of SIGPIPE.
"$prefix/bin/biped" list --plugin "$work/plugin-build/example_pd.so" > "$work/list.txt" || fail "the installed program cannot list the plugin"
grep -q pd_limited "$work/list.txt" || fail "the installed program does not list pd_limited"
"$prefix/bin/biped" simulate --config "$prefix/share/biped/experiments/scenarios/rabbit_walk.toml" \
  --plugin "$work/plugin-build/example_pd.so" --set controller=pd_limited --set plant=closed-form --set gait.steps=2 \
  --out "$work/run" > "$work/run.log" 2>&1 || { cat "$work/run.log"; fail "the installed program failed to run the plugin"; }
/usr/bin/python3 - "$work/run/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
c = s["configuration"]
assert s["status"] == "ok", s["status"]
assert s["steps_completed"] == 2, s["steps_completed"]
assert c["controller"]["name"] == "pd_limited", c["controller"]
assert c["robot"] == "biped/robots/rabbit.toml", c["robot"]  # echoed relative to the data folder
assert max(s["rms_error"]) < 0.05, s["rms_error"]
print("plugin run: status", s["status"], "steps", s["steps_completed"], "worst rms", max(s["rms_error"]))
PY

cmake -S "$(dirname "$0")/consumer" -B "$work/consumer-build" -DCMAKE_PREFIX_PATH="$prefix" > "$work/consumer.log" 2>&1 \
  || { cat "$work/consumer.log"; fail "configuring a program against find_package(biped) failed"; }
cmake --build "$work/consumer-build" >> "$work/consumer.log" 2>&1 || { cat "$work/consumer.log"; fail "building a program against biped::model failed"; }
# Outside the prefix the program has no share/biped beside it: refused, naming BIPED_DATA_DIR; with it set, found.
if "$work/consumer-build/biped_consumer" > /dev/null 2> "$work/consumer.err"; then fail "a program outside the prefix found data without BIPED_DATA_DIR"; fi
grep -q "set BIPED_DATA_DIR" "$work/consumer.err" || { cat "$work/consumer.err"; fail "the missing-data error does not name BIPED_DATA_DIR"; }
BIPED_DATA_DIR="$prefix/share/biped" "$work/consumer-build/biped_consumer" > "$work/consumer.txt"
"$prefix/bin/biped" model --q 0,0.3,0,0,0,0,0,0,0 > "$work/model.json"
/usr/bin/python3 - "$work/consumer.txt" "$work/model.json" "$expected_data" <<'PY'
import json, sys
lines = open(sys.argv[1]).read().split("\n")
assert lines[0] == "data " + sys.argv[3], lines[0]
M = json.load(open(sys.argv[2]))["M"]
entries = [l.split() for l in lines[1:] if l]
assert len(entries) == len(M) ** 2, len(entries)
worst = max(abs(float(v) - M[int(i)][int(j)]) for _, i, j, v in entries)
assert worst <= 1e-12 * max(abs(x) for row in M for x in row), worst
print("consumer program: M agrees with the installed biped model to", worst)
PY
echo "install test passed"
