"""`pip install --no-build-isolation .`: the Python module `biped` (experiments/python) and the data
it reads (robots, gains, gaits, scenarios, sweeps, report scripts), built by the project's CMake.

The module goes to site-packages (with its type stubs, biped.pyi), the data to <prefix>/share/biped,
where the module finds it (biped/support/data_directory.hpp: share/biped up to four folders above
the module), exactly as `cmake --install` lays them out. CMake builds in build/pip, or in the build
folder named by BIPED_CMAKE_BUILD_DIR (an existing build is reused: only what changed is built).
Needs Debian's python3-setuptools, python3-wheel and pybind11-dev (scripts/install-deps.sh);
docs/python.md, "Building and importing".
"""
import os
import re
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = os.path.dirname(os.path.abspath(__file__))
BUILD = os.path.abspath(os.environ.get("BIPED_CMAKE_BUILD_DIR") or os.path.join(ROOT, "build", "pip"))


def cmake(*args):
    subprocess.check_call(["cmake", *args])


_configured = []


def configured():
    """The CMake build folder, configured (once per run of this script) for this interpreter; an
    existing build keeps its settings."""
    if not _configured:
        fresh = not os.path.exists(os.path.join(BUILD, "CMakeCache.txt"))
        settings = ["-DCMAKE_BUILD_TYPE=Release", "-DBIPED_PYTHON=ON", f"-DBIPED_PYTHON_EXECUTABLE={sys.executable}"]
        cmake("-S", ROOT, "-B", BUILD, *(settings if fresh else []))
        _configured.append(BUILD)
    return BUILD


def data_files():
    """The data as `cmake --install --component data` lays it out, relative to the prefix."""
    staging = os.path.join(configured(), "pip-data")
    shutil.rmtree(staging, ignore_errors=True)
    cmake("--install", BUILD, "--component", "data", "--prefix", staging)
    files = {}
    for folder, _, names in os.walk(staging):
        if names:
            files[os.path.relpath(folder, staging)] = [os.path.join(folder, n) for n in sorted(names)]
    return sorted(files.items())


class CMakeBuild(build_ext):
    """Builds the module with CMake (target biped_python) and copies it and its stubs in place."""

    def build_extension(self, ext):
        cmake("--build", configured(), "--target", "biped_python", "-j", str(os.cpu_count() or 1))
        built = os.path.join(BUILD, "python", os.path.basename(self.get_ext_filename(ext.name)))
        if not os.path.exists(built):
            sys.exit(f"setup.py: CMake built no {built} (is BIPED_PYTHON_EXECUTABLE {sys.executable}?)")
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copy(built, target)
        shutil.copy(os.path.join(ROOT, "experiments", "python", "biped.pyi"), os.path.join(os.path.dirname(target), "biped.pyi"))


def version():
    with open(os.path.join(ROOT, "CMakeLists.txt")) as f:
        return re.search(r"project\(biped VERSION ([0-9.]+)", f.read()).group(1)


setup(
    name="biped",
    version=version(),
    description="Simulation and control workbench for planar biped robots",
    license="Apache-2.0",
    license_files=["LICENSE"],
    python_requires=">=3.9",
    install_requires=["numpy"],
    ext_modules=[Extension("biped", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    data_files=data_files(),
    zip_safe=False,
)
