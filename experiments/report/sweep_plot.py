#!/usr/bin/python3
"""Draws a sweep summary (PNG): one metric of the rows of `biped sweep` against one parameter, one
line per value of the other parameters. Called by `biped sweep plot`; usable on its own:

    /usr/bin/python3 experiments/report/sweep_plot.py OUT_DIR_OR_RESULTS.jsonl [--x alpha] [--series controller]
        [--metric worst_rms_error | rms_error[q3] | peak_abs_torque[q5] | steps_completed | contact.peak_friction_ratio ...]
        [--out FILE.png] [--linear-y] [--log-x]

Runs with status "error" have no metrics: they are counted in the legend; runs that fell are
drawn hollow, runs stopped at a stance-contact limit (status lift-off, slip, impact-slip,
no-lift-off) as crosses. Statuses: docs/experiments.md ("Results").
"""
import argparse
import json
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402

UNITS = {"rms_error": "rad", "max_abs_error": "rad", "worst_rms_error": "rad", "peak_abs_torque": "N m",
         "end_time": "s", "fall_time": "s", "rms_gamma": "rad/s^2", "rms_gamma_minus_gamma_hat": "rad/s^2",
         "contact.min_normal_force": "N", "contact.min_normal_force_time": "s", "contact.peak_friction_ratio": "-",
         "contact.peak_friction_ratio_time": "s", "contact.first_violation_time": "s"}
# Statuses of a run that the stance contact's limits stopped (contact_limits = "stop").
CONTACT_STATUSES = ("lift-off", "slip", "impact-slip", "no-lift-off")


def fail(message):
    print("sweep plot: " + message, file=sys.stderr)
    sys.exit(2)


def load(path):
    results = os.path.join(path, "results.jsonl") if os.path.isdir(path) else path
    rows = []
    try:
        with open(results) as f:
            for line in f:
                if line.endswith("\n"):  # a partial last line is an interrupted write, not a row
                    rows.append(json.loads(line))
    except OSError as e:
        fail(f"cannot read {results}: {e}")
    axes = None
    meta = os.path.join(path, "sweep.json") if os.path.isdir(path) else None
    if meta and os.path.exists(meta):
        with open(meta) as f:
            axes = [a["name"] for a in json.load(f)["axes"]]
    if not rows:
        fail(f"{results} has no rows")
    return rows, axes, results


def metric_value(row, metric):
    m = re.fullmatch(r"([a-z_]+)(?:\.([a-z_]+))?(?:\[q(\d)\])?", metric)
    if not m:
        fail(f"--metric '{metric}': expected NAME, NAME[qJ] or GROUP.NAME, e.g. worst_rms_error, rms_error[q3], "
             f"contact.peak_friction_ratio")
    name, field, joint = m.group(1), m.group(2), m.group(3)
    metrics = row.get("metrics")
    if metrics is None:
        return None
    if name not in metrics:
        fail(f"--metric '{metric}': rows have no metric '{name}'; valid: {', '.join(metrics)}")
    v = metrics[name]
    if isinstance(v, dict):
        if field is None or field not in v:
            fail(f"--metric '{metric}': '{name}' is a group; choose one of {', '.join(name + '.' + k for k in v)}")
        v = v[field]
        if v is not None and not isinstance(v, (int, float)):
            fail(f"--metric '{metric}' is not a number")
    elif field is not None:
        fail(f"--metric '{metric}': '{name}' is not a group")
    if joint is None:
        if isinstance(v, list):
            fail(f"--metric '{name}' is per joint; choose one, e.g. {name}[q1]")
        return float(v) if v is not None else None
    j = int(joint)
    # Lists of 8 are joints q1..q8 (the actuated ones), lists of 9 are q0..q8.
    offset = 1 if len(v) == 8 else 0
    if not 0 <= j - offset < len(v):
        fail(f"--metric '{metric}': joint q{j} is not in this metric")
    return float(v[j - offset])


def scalar(v):
    return isinstance(v, (int, float, str, bool))


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("input")
    p.add_argument("--x")
    p.add_argument("--series")
    p.add_argument("--metric", default="worst_rms_error")
    p.add_argument("--out")
    p.add_argument("--linear-y", action="store_true")
    p.add_argument("--log-x", action="store_true")
    a = p.parse_args()

    rows, axes, results = load(a.input)
    names = axes or list(rows[0]["parameters"])
    varying = [n for n in names if scalar(rows[0]["parameters"].get(n, ""))
               and len({json.dumps(r["parameters"].get(n)) for r in rows}) > 1]
    x = a.x or next((n for n in varying if all(isinstance(r["parameters"].get(n), (int, float)) for r in rows)), None)
    if x is None:
        fail("no numeric parameter varies in these rows; give --x")
    if any(x not in r["parameters"] for r in rows):
        fail(f"--x '{x}' is not a parameter of every row; parameters: {', '.join(rows[0]['parameters'])}")
    series_keys = [a.series] if a.series else [n for n in varying if n != x]
    for k in series_keys:
        if k not in rows[0]["parameters"]:
            fail(f"--series '{k}' is not a parameter; parameters: {', '.join(rows[0]['parameters'])}")

    groups = {}
    for r in rows:
        label = ", ".join(f"{k}={r['parameters'][k]}" if len(series_keys) > 1 else str(r["parameters"][k])
                          for k in series_keys) or a.metric
        groups.setdefault(label, []).append(r)

    fig, ax = plt.subplots(figsize=(7, 4.5))
    log_y = not a.linear_y
    for label, group in groups.items():
        points = sorted((float(r["parameters"][x]), metric_value(r, a.metric), r["status"]) for r in group
                        if r["status"] != "error")
        points = [(px, py, s) for px, py, s in points if py is not None and not (log_y and py <= 0)]
        errors = sum(r["status"] == "error" for r in group)
        text = label + (f" ({errors} error{'s' if errors > 1 else ''})" if errors else "")
        line, = ax.plot([q[0] for q in points], [q[1] for q in points], "-", label=text)
        for px, py, s in points:
            if s in CONTACT_STATUSES:
                ax.plot(px, py, "x", color=line.get_color(), ms=5)
            else:
                ax.plot(px, py, "o", color=line.get_color(), mfc="none" if s == "fell" else line.get_color(), ms=4)
    if log_y:
        ax.set_yscale("log")
    if a.log_x:
        ax.set_xscale("log")
        # Few decades: label the swept values themselves rather than powers of ten.
        ax.set_xticks(sorted({float(r["parameters"][x]) for r in rows}))
        ax.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    base = re.sub(r"\[.*", "", a.metric)
    unit = UNITS.get(base)
    ax.set_xlabel(x)
    ax.set_ylabel(a.metric + (f" ({unit})" if unit else ""))
    ax.set_title(f"{a.metric} against {x} ({len(rows)} runs; hollow: fell; x: stopped at a contact limit)", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    out = a.out or os.path.join(a.input if os.path.isdir(a.input) else os.path.dirname(os.path.abspath(results)),
                                re.sub(r"[^A-Za-z0-9_.-]+", "_", f"{a.metric}_vs_{x}") + ".png")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"sweep plot: wrote {out}", file=sys.stderr)


if __name__ == "__main__":
    main()
