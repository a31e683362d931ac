"""Shared code of the nine-link results baseline: record_baseline.py writes the fixtures of
tests/fixtures/baseline/, compare_baseline.py checks a `biped` binary against them (ctest
baseline:nine_link_results_unchanged). Both run the same commands and read their outputs with the
same functions below; only what they do with the values differs.

What is recorded (docs: the fixtures' "about" field repeats it):
  * `biped reproduce` on the paper scenario (default config) and on
    experiments/scenarios/walking.toml: for every controller, its summary.json without the
    configuration echo and without wall_time / real_time_factor (wall clock), plus a deterministic
    subset of its timeseries.csv (every STRIDE-th sample and the last one, every column);
  * `biped sweep` of every shipped sweep file (experiments/sweeps/*.toml): per row of results.jsonl,
    status, error and every metric, keyed by the row's parameters (not by run id: the id hashes the
    whole configuration echo, which a refactor may legitimately reformat), plus runs_total and the
    number of rows. paper_1000.toml is run as its own shard 1/4 (`--shard 1/4`: runs whose index
    % 4 == 0, 251 of the 1002) to keep the test under a minute on 2 cores and the fixture small.
Not recorded: configuration echoes (summary "configuration", base_configuration.json, sweep.json
apart from runs_total, the row's parameters used as its key), run ids and indices, paths, versions,
fingerprints, wall-clock times, report.md (4-digit copies of summary values plus wall times), the
figures (PNG/SVG drawn from the same samples).

Values are flattened to key paths joined with "/": dicts by key, lists by index plus "<list>/#"
for their length (so an empty list that gains entries is noticed). A fixture file holds
{"about", "recorded_from_commit", "case": {...the command...}, "values": {group: {key: value}}};
a value's full path is <case>/<group>/<key>.

Comparison: numbers to a relative tolerance (default 1e-12, absolute 1e-300 for exact zeros);
timeseries.csv values are printed with 10 significant digits, so there one unit in the last
printed digit is tolerated too (what a 1e-12 change can do at a rounding boundary; the full-
precision summary metrics computed from every sample are held to 1e-12). Strings, booleans and
nulls must be equal. Keys present now but not recorded are ignored; a recorded key that is missing
is a failure.
"""

import concurrent.futures
import glob
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

DEFAULT_RTOL = 1e-12
ATOL = 1e-300

# summary.json keys that are not results: the configuration echo and the wall-clock figures.
SUMMARY_EXCLUDED = ("configuration", "wall_time", "real_time_factor")
# results.jsonl row keys that are not results: identity/echo (parameters become the row's key) and wall clock.
SWEEP_ROW_EXCLUDED = ("id", "index", "parameters", "wall_time")
# Sweeps run as a subset: file name -> shard (the CLI's own --shard I/N, runs whose index % N == I - 1).
SWEEP_SHARDS = {"paper_1000.toml": "1/4"}
# Timeseries subset of the reproductions: every STRIDE-th sample (and the last).
REPRODUCE_CASES = [
    {"name": "reproduce_paper", "kind": "reproduce", "args": ["reproduce"], "timeseries_stride": 200},
    {"name": "reproduce_walking", "kind": "reproduce",
     "args": ["reproduce", "--config", "experiments/scenarios/walking.toml"], "timeseries_stride": 2000},
]
TIMESERIES_DIGITS = 10  # csv.precision(10) in experiments/scenario_runner.cpp (writeRunOutputs)


def repo_root():
    return os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))


def default_cases(source_dir):
    """The commands recorded: both reproductions, then every shipped sweep file."""
    cases = [dict(c) for c in REPRODUCE_CASES]
    for path in sorted(glob.glob(os.path.join(source_dir, "experiments", "sweeps", "*.toml"))):
        base = os.path.basename(path)
        case = {"name": "sweep_" + base[:-len(".toml")], "kind": "sweep",
                "args": ["sweep", os.path.join("experiments", "sweeps", base)]}
        if base in SWEEP_SHARDS:
            case["shard"] = SWEEP_SHARDS[base]
        cases.append(case)
    return cases


# ---------------------------------------------------------------- flattening


def flatten(value, prefix, out):
    """Dicts by key, lists by index plus "<prefix>/#" = length; scalars as they are."""
    if isinstance(value, dict):
        for k, v in value.items():
            flatten(v, f"{prefix}/{k}" if prefix else str(k), out)
    elif isinstance(value, list):
        out[f"{prefix}/#" if prefix else "#"] = len(value)
        for i, v in enumerate(value):
            flatten(v, f"{prefix}/{i}" if prefix else str(i), out)
    else:
        out[prefix] = value
    return out


def parameters_key(parameters):
    """The key of a sweep row: its parameters, sorted, values as compact JSON."""
    return ",".join(f"{k}={json.dumps(parameters[k], separators=(',', ':'), sort_keys=True)}"
                    for k in sorted(parameters))


def csv_number(text):
    if text == "":
        return None  # a quantity the controller does not have (Gamma_hat, W_norm without an observer)
    try:
        v = int(text)
        return v
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text  # e.g. the stance column: "right" / "left"


# ---------------------------------------------------------------- reading the outputs


def read_reproduce(out_dir, case):
    """{group: {key: value}} of one `biped reproduce` output directory."""
    groups = {}
    stride = case["timeseries_stride"]
    controllers = sorted(d for d in os.listdir(out_dir) if os.path.isfile(os.path.join(out_dir, d, "summary.json")))
    groups["controllers"] = flatten(controllers, "", {})
    for c in controllers:
        with open(os.path.join(out_dir, c, "summary.json")) as f:
            summary = json.load(f)
        for k in SUMMARY_EXCLUDED:
            summary.pop(k, None)
        groups[f"{c}/summary"] = flatten(summary, "", {})
        with open(os.path.join(out_dir, c, "timeseries.csv")) as f:
            header = f.readline().rstrip("\n").split(",")
            rows = {}
            last_index, last_line = -1, None
            for i, line in enumerate(f):
                if i % stride == 0:
                    rows[i] = line
                last_index, last_line = i, line
            if last_line is not None:
                rows[last_index] = last_line
        groups[f"{c}/timeseries"] = {"#rows": last_index + 1,
                                 "#columns": len(header)}
        for i in sorted(rows):
            fields = rows[i].rstrip("\n").split(",")
            if len(fields) != len(header):
                raise RuntimeError(f"{c}/timeseries.csv: sample {i} has {len(fields)} fields, header {len(header)}")
            groups[f"{c}/timeseries/sample {i}"] = {h: csv_number(v) for h, v in zip(header, fields)}
    return groups


def read_sweep(out_dir, case):
    """{group: {key: value}} of one `biped sweep` output directory."""
    groups = {}
    with open(os.path.join(out_dir, "sweep.json")) as f:
        meta = json.load(f)
    rows = []
    with open(os.path.join(out_dir, "results.jsonl")) as f:
        for line in f:
            if line.strip():
                rows.append(json.loads(line))
    groups["sweep"] = {"runs_total": meta["runs_total"], "rows": len(rows)}
    for row in rows:
        key = parameters_key(row["parameters"])
        if key in groups:
            raise RuntimeError(f"{case['name']}: two rows with the parameters {key}")
        for k in SWEEP_ROW_EXCLUDED:
            row.pop(k, None)
        groups[key] = flatten(row, "", {})
    return groups


# ---------------------------------------------------------------- running


def command_line(biped, case, out_dir, jobs):
    cmd = [biped] + case["args"] + ["--out", out_dir]
    if case["kind"] == "sweep":
        cmd += ["--jobs", str(jobs), "--quiet"]
        if "shard" in case:
            cmd += ["--shard", case["shard"]]
    return cmd


def run_case(biped, source_dir, case, work_dir, jobs=1):
    """Runs one case (cwd: the source tree, as scripts/reproduce.sh does) and returns (groups, seconds)."""
    out_dir = os.path.join(work_dir, case["name"])
    if os.path.exists(out_dir):
        shutil.rmtree(out_dir)
    cmd = command_line(biped, case, out_dir, jobs)
    log_path = os.path.join(work_dir, case["name"] + ".log")
    start = time.monotonic()
    with open(log_path, "w") as log:
        status = subprocess.run(cmd, cwd=source_dir, stdout=log, stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL).returncode
    seconds = time.monotonic() - start
    if status != 0:
        with open(log_path) as log:
            tail = log.read()[-3000:]
        raise RuntimeError(f"{case['name']}: exit status {status}: {' '.join(cmd)}\n{tail}")
    groups = (read_reproduce if case["kind"] == "reproduce" else read_sweep)(out_dir, case)
    if not os.environ.get("BASELINE_KEEP_OUTPUT"):
        shutil.rmtree(out_dir, ignore_errors=True)  # the walking reproduction writes ~120 MB of CSV
    return groups, seconds


def run_cases(biped, source_dir, cases, work_dir, parallel, jobs, progress=sys.stderr):
    """Runs the cases, `parallel` commands at a time, longest first; returns {name: (groups, seconds)}."""
    order = sorted(cases, key=lambda c: -c.get("recorded_seconds", 0.0))
    results = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, parallel)) as pool:
        futures = {pool.submit(run_case, biped, source_dir, c, work_dir, jobs): c for c in order}
        for fut in concurrent.futures.as_completed(futures):
            case = futures[fut]
            groups, seconds = fut.result()
            print(f"baseline: {case['name']}: ran in {seconds:.1f} s", file=progress, flush=True)
            results[case["name"]] = (groups, seconds)
    return results


def make_work_dir(keep):
    d = tempfile.mkdtemp(prefix="biped-baseline-")
    if keep:
        os.environ["BASELINE_KEEP_OUTPUT"] = "1"
    return d


# ---------------------------------------------------------------- fixtures


def fixture_path(fixture_dir, name):
    return os.path.join(fixture_dir, name + ".json")


def write_fixture(path, about, commit, case, groups):
    """One group per line: compact, and a re-recording diffs by run."""
    header = {"about": about, "recorded_from_commit": commit, "case": case}
    lines = ["{"]
    for k, v in header.items():
        lines.append(f" {json.dumps(k)}: {json.dumps(v, sort_keys=True)},")
    lines.append(' "values": {')
    names = sorted(groups)
    for i, g in enumerate(names):
        sep = "," if i + 1 < len(names) else ""
        lines.append(f"  {json.dumps(g)}: {json.dumps(groups[g], separators=(',', ':'), allow_nan=True)}{sep}")
    lines.append(" }")
    lines.append("}")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def read_fixtures(fixture_dir):
    paths = sorted(glob.glob(os.path.join(fixture_dir, "*.json")))
    if not paths:
        raise RuntimeError(f"{fixture_dir}: no fixture (*.json); record them with tests/baseline/record_baseline.py")
    fixtures = []
    for p in paths:
        with open(p) as f:
            fixtures.append(json.load(f))
    return fixtures


# ---------------------------------------------------------------- comparison


def is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def last_digit_unit(x, digits):
    """One unit in the last of `digits` significant digits of x (0 for x == 0)."""
    if x == 0 or not math.isfinite(x):
        return 0.0
    return 10.0 ** (math.floor(math.log10(abs(x))) - (digits - 1))


def values_match(recorded, new, rtol, printed_digits=None):
    if is_number(recorded):
        if not is_number(new):
            return False
        a, b = float(recorded), float(new)
        if math.isnan(a) or math.isnan(b):
            return math.isnan(a) and math.isnan(b)
        if math.isinf(a) or math.isinf(b):
            return a == b
        tol = max(rtol * abs(a), ATOL)
        if printed_digits:
            tol = max(tol, 1.0000001 * max(last_digit_unit(a, printed_digits), last_digit_unit(b, printed_digits)))
        return abs(a - b) <= tol
    if isinstance(recorded, bool) or recorded is None or isinstance(recorded, str):
        return type(new) is type(recorded) and new == recorded
    return new == recorded


def describe_difference(recorded, new):
    if is_number(recorded) and is_number(new) and recorded != 0:
        return f" (relative {abs(float(new) - float(recorded)) / abs(float(recorded)):.3g})"
    return ""


def compare_groups(case_name, recorded, new, rtol, report):
    """Prints every mismatch; returns (compared, mismatched, missing)."""
    compared = mismatched = missing = 0
    for group, values in recorded.items():
        new_values = new.get(group)
        digits = TIMESERIES_DIGITS if "/timeseries/sample " in group else None
        for key, rec in values.items():
            compared += 1
            path = f"{case_name}/{group}/{key}"
            if new_values is None or key not in new_values:
                missing += 1
                print(f"MISSING  {path}: recorded {json.dumps(rec)}, new output has no such value", file=report)
                continue
            got = new_values[key]
            if not values_match(rec, got, rtol, digits):
                mismatched += 1
                print(f"MISMATCH {path}: recorded {json.dumps(rec)}, new {json.dumps(got)}{describe_difference(rec, got)}",
                      file=report)
    return compared, mismatched, missing
