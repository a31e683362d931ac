"""Shared pieces of the Python module's tests (tests/python, ctest label python; docs/python.md).

ctest sets PYTHONPATH to the built module and BIPED_EXECUTABLE to the command line whose outputs
the module must reproduce; BIPED_EXAMPLE_PD_PLUGIN is the example controller plugin.
"""
import json
import os
import subprocess

import pytest

SOURCE_DIR = os.environ.get("BIPED_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))


def executable():
    path = os.environ.get("BIPED_EXECUTABLE")
    if not path:
        pytest.fail("BIPED_EXECUTABLE is not set (the tests run under ctest, tests/python/CMakeLists.txt)")
    return path


def run_cli(*args, check=True):
    """Runs `biped ARGS...`; returns the CompletedProcess (text)."""
    done = subprocess.run([executable(), *map(str, args)], capture_output=True, text=True, timeout=120)
    if check and done.returncode != 0:
        raise AssertionError(f"biped {' '.join(map(str, args))} exited {done.returncode}: {done.stderr}")
    return done


def cli_error(*args):
    """The message `biped ARGS...` prints for an error (stderr without 'biped: error: ')."""
    done = run_cli(*args, check=False)
    assert done.returncode != 0, f"biped {' '.join(map(str, args))} succeeded"
    line = done.stderr.strip().splitlines()[-1]
    for prefix in ("biped: error: unphysical actual model: ", "biped: error: "):
        if line.startswith(prefix):
            return line[len(prefix):]
    return line


def cli_json(*args):
    return json.loads(run_cli(*args).stdout)


def fixture(name):
    with open(os.path.join(SOURCE_DIR, "tests", "fixtures", name)) as f:
        return json.load(f)
