#!/usr/bin/env bash
# Installs the Debian packages the project builds and tests with. Idempotent: packages that
# are already installed are not touched, and apt is not called at all when nothing is missing.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libsimbody-dev libeigen3-dev catch2 libcli11-dev
  libtomlplusplus-dev nlohmann-json3-dev libmuparser-dev libbenchmark-dev libnlopt-cxx-dev
  python3-sympy python3-numpy python3-matplotlib python3-pil
  parallel slurm-wlm munge
  clang libclang-rt-14-dev  # libFuzzer targets of the parsers (scripts/fuzz.sh, tests/fuzz/README.md)
  chromium  # the animated walk in a real headless browser (tests/experiments/browser_animation_test.sh)
  libmujoco-dev liburdfdom-dev  # biped export: MuJoCo and urdfdom read the exported models (tests/experiments/test_export.cpp)
  pybind11-dev python3-dev python3-pytest mypy  # the Python module (experiments/python), its pytest suite and its type stubs' check (tests/python)
  python3-pip python3-setuptools python3-wheel  # pip install --no-build-isolation . (setup.py; test install:pip_install)
  libhdf5-dev python3-h5py  # the time series as HDF5 (record_format = "hdf5"), read back by h5py
  coinor-libipopt-dev  # IPOPT (with MUMPS): the collocation gait designer (gaits/collocation_optimizer.cpp)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
"${sudo_cmd[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
