#!/usr/bin/python3
# Checks that a biped binary reproduces the recorded nine-link results (tests/fixtures/baseline/,
# written by record_baseline.py): reruns each fixture's command into a temporary directory and
# compares every recorded value to a relative 1e-12 (strings, booleans and nulls exactly; the
# rules are in baseline_common.py). Prints each mismatch with its key path, recorded and new value;
# exits 1 on any mismatch or missing value, 2 when a command fails. Values not recorded are ignored.
# ctest: baseline:nine_link_results_unchanged (tests/CMakeLists.txt).
#   /usr/bin/python3 tests/baseline/compare_baseline.py --biped build/bin/biped
import argparse
import os
import shutil
import sys
import time

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import baseline_common as bc  # noqa: E402


def main():
    p = argparse.ArgumentParser(description="Compare a biped binary's results with the recorded baseline.")
    p.add_argument("--biped", required=True, help="the biped binary to check")
    p.add_argument("--fixtures", default=os.path.join(bc.repo_root(), "tests", "fixtures", "baseline"),
                   help="fixture directory (default tests/fixtures/baseline)")
    p.add_argument("--source-dir", default=bc.repo_root(),
                   help="source tree of that binary: the commands run there (default: this script's tree)")
    p.add_argument("--rtol", type=float, default=bc.DEFAULT_RTOL, help="relative tolerance (default 1e-12)")
    p.add_argument("--parallel", type=int, default=2, help="commands run at a time (default 2)")
    p.add_argument("--only", action="append", help="compare only this case (e.g. sweep_gains); repeatable")
    p.add_argument("--keep-output", action="store_true", help="keep the runs' output directories")
    a = p.parse_args()
    start = time.monotonic()
    fixtures = bc.read_fixtures(a.fixtures)
    if a.only:
        fixtures = [f for f in fixtures if f["case"]["name"] in a.only]
        if not fixtures:
            print(f"compare: no fixture named {a.only}", file=sys.stderr)
            return 2
    commits = sorted({f.get("recorded_from_commit", "?") for f in fixtures})
    work = bc.make_work_dir(a.keep_output)
    try:
        results = bc.run_cases(os.path.abspath(a.biped), os.path.abspath(a.source_dir),
                               [f["case"] for f in fixtures], work, a.parallel, jobs=1)
    except RuntimeError as e:
        print(f"compare: a command failed: {e}", file=sys.stderr)
        return 2
    finally:
        if not a.keep_output:
            shutil.rmtree(work, ignore_errors=True)
    compared = mismatched = missing = 0
    for f in fixtures:
        c, mm, mi = bc.compare_groups(f["case"]["name"], f["values"], results[f["case"]["name"]][0], a.rtol, sys.stdout)
        compared, mismatched, missing = compared + c, mismatched + mm, missing + mi
    ok = mismatched == 0 and missing == 0
    print(f"compare: {compared} recorded values (from commit {', '.join(commits)}) against {a.biped}: "
          f"{compared - mismatched - missing} equal to rtol {a.rtol:g}, {mismatched} differ, {missing} missing; "
          f"{time.monotonic() - start:.1f} s{'' if not a.keep_output else '; outputs in ' + work}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
