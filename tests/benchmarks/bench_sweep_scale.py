#!/usr/bin/env python3
"""Million-run sweeps: what `biped sweep` spends before and around the runs it touches. A sweep
file of one axis with 1e6 values (alpha, a seeded range; single support, 0.05 s per run) and one
of 1e6 values of a controller parameter; each command a fresh process, its wall time and peak
resident memory (wait4) printed:

  * `--check` of each (validation, run count, fingerprint);
  * `--list` of the first (every run's id and parameters, to /dev/null);
  * a Slurm-style shard of 1000 runs (`--shard 1/1000`): time until its first row is on disk, the
    whole shard, and its peak memory;
  * the same command again: a resume that finds every run done (one streaming pass over the rows);
  * `biped sweep merge` of that shard's directory (1e6 runs expected, 1000 present).

Figures: docs/performance.md ("Million-run sweeps").

    /usr/bin/python3 tests/benchmarks/bench_sweep_scale.py [--biped build/bin/biped] [--runs 1000000]
"""
import argparse
import os
import subprocess
import tempfile
import time


def measured(command, first_row=None):
    """Runs `command` (stdout to /dev/null); returns (wall s, peak RSS MB, s until `first_row` has a line)."""
    start = time.perf_counter()
    with open(os.devnull, "w") as null:
        process = subprocess.Popen(command, stdout=null, stderr=subprocess.PIPE, text=True)
    first = None
    while first_row and first is None:
        if os.path.exists(first_row) and os.path.getsize(first_row) > 0:
            first = time.perf_counter() - start
        elif process.poll() is not None:
            break
        else:
            time.sleep(0.002)
    _, status, usage = os.wait4(process.pid, 0)
    wall = time.perf_counter() - start
    errors = process.stderr.read()
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit(f"{' '.join(command)} failed: {errors}")
    return wall, usage.ru_maxrss / 1024.0, first


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--biped", default="build/bin/biped")
    parser.add_argument("--runs", type=int, default=1000000)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as scratch:
        files = {}
        for name, key, lo, hi in (("alpha", "alpha", 0.0, 1.0), ("parameter", "controller.lambda", 0.01, 1.0)):
            path = os.path.join(scratch, f"{name}.toml")
            with open(path, "w") as f:
                f.write('[base]\nset = { mode = "single-support", duration = 0.05 }\n'
                        f'[[axis]]\nkey = "{key}"\nrange = {{ min = {lo}, max = {hi}, count = {args.runs}, seed = 1 }}\n')
            files[name] = path
        print(f"{args.runs} runs per sweep file; load average before: {open('/proc/loadavg').read().split()[:3]}")
        for name, path in files.items():
            wall, rss, _ = measured([args.biped, "sweep", path, "--check"])
            print(f"--check ({name} axis): {wall:.2f} s, {rss:.0f} MB")
        wall, rss, _ = measured([args.biped, "sweep", files["alpha"], "--list"])
        print(f"--list (alpha axis, to /dev/null): {wall:.2f} s, {rss:.0f} MB")
        out = os.path.join(scratch, "shard")
        shard = [args.biped, "sweep", files["alpha"], "--shard", "1/1000", "--out", out, "--quiet"]
        wall, rss, first = measured(shard, first_row=os.path.join(out, "results.jsonl"))
        print(f"shard 1/1000 ({args.runs // 1000} runs): first row after {first:.2f} s, all in {wall:.1f} s, "
              f"{rss:.0f} MB")
        wall, rss, _ = measured(shard)
        print(f"the same shard again (every run done, resumed): {wall:.2f} s, {rss:.0f} MB")
        wall, rss, _ = measured([args.biped, "sweep", "merge", out, "--out", os.path.join(scratch, "merged.jsonl"),
                                 "--allow-missing"])
        print(f"merge of the shard (1000 rows of {args.runs}): {wall:.2f} s, {rss:.0f} MB")


if __name__ == "__main__":
    main()
