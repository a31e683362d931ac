#!/usr/bin/python3
# Records the nine-link results baseline: runs `biped reproduce` (paper and walking scenarios) and
# every shipped sweep (experiments/sweeps/*.toml; paper_1000.toml as its shard 1/4) with the given
# binary and writes one fixture per command into the output directory (tests/fixtures/baseline/).
# What is kept and what is left out: tests/baseline/baseline_common.py (its docstring);
# compare_baseline.py checks a binary against the fixtures (ctest baseline:nine_link_results_unchanged).
#
# The fixtures in tests/fixtures/baseline/ were recorded from commit
# b5b7451a13f5dc671837f95bff4279f8599d36d6 (its biped target built as scripts/build.sh does), with
#   /usr/bin/python3 tests/baseline/record_baseline.py --biped build/bin/biped --source-dir . \
#       --out tests/fixtures/baseline
# Against those of 62ff94b (compare_baseline.py --fixtures OLD): every value is equal; the one
# change is sweep_nine_link_walk_uncertainty's new torque_filter axis (issue 21: each law alone and
# with the contact torque filter), whose 32 runs with torque_filter = "none" equal the 32 runs
# recorded before value for value, beside 32 new runs with the filter.
# Run with /usr/bin/python3 (the interpreter with numpy and matplotlib, which `biped reproduce` uses).
import argparse
import os
import shutil
import subprocess
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import baseline_common as bc  # noqa: E402


def source_commit(path):
    try:
        out = subprocess.run(["git", "-C", path, "rev-parse", "HEAD"], capture_output=True, text=True, check=True)
        dirty = subprocess.run(["git", "-C", path, "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, check=True).stdout.strip()
        return out.stdout.strip() + (" (with uncommitted changes)" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def main():
    p = argparse.ArgumentParser(description="Record the nine-link results baseline (tests/fixtures/baseline/).")
    p.add_argument("--biped", required=True, help="the biped binary to record from")
    p.add_argument("--out", required=True, help="fixture directory to write (e.g. tests/fixtures/baseline)")
    p.add_argument("--source-dir", default=bc.repo_root(),
                   help="source tree of that binary: the commands run there (scenario and sweep files)")
    p.add_argument("--commit", help="commit recorded in the fixtures (default: git HEAD of --source-dir)")
    p.add_argument("--parallel", type=int, default=2, help="commands run at a time (default 2)")
    p.add_argument("--keep-output", action="store_true", help="keep the runs' output directories")
    a = p.parse_args()
    biped = os.path.abspath(a.biped)
    source_dir = os.path.abspath(a.source_dir)
    commit = a.commit or source_commit(source_dir)
    cases = bc.default_cases(source_dir)
    work = bc.make_work_dir(a.keep_output)
    results = bc.run_cases(biped, source_dir, cases, work, a.parallel, jobs=1)
    os.makedirs(a.out, exist_ok=True)
    about = ("Results of the nine-link robot recorded by tests/baseline/record_baseline.py and checked by "
             "compare_baseline.py to a relative 1e-12 (see baseline_common.py for what is kept and left out). "
             "Full key path: <case>/<group>/<key>.")
    total = 0
    for case in cases:
        groups, seconds = results[case["name"]]
        recorded = dict(case, recorded_seconds=round(seconds, 1))
        bc.write_fixture(bc.fixture_path(a.out, case["name"]), about, commit, recorded, groups)
        n = sum(len(v) for v in groups.values())
        total += n
        print(f"record: {case['name']}: {n} values -> {bc.fixture_path(a.out, case['name'])}", file=sys.stderr)
    print(f"record: {total} values from commit {commit}; outputs in {work}" if a.keep_output
          else f"record: {total} values from commit {commit}", file=sys.stderr)
    if not a.keep_output:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
