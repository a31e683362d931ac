#!/usr/bin/python3
"""Draws a sweep summary: one metric of the rows of `biped sweep` against one parameter, one line
per value of the other parameters, as PNG (300 dpi), PDF and SVG. Called by `biped sweep plot`;
usable on its own:

    /usr/bin/python3 experiments/report/sweep_plot.py OUT_DIR_OR_RESULTS.jsonl [--x alpha] [--series controller]
        [--metric worst_rms_error | rms_error[q3] | peak_abs_torque[q5] | steps_completed | contact.peak_friction_ratio ...]
        [--out FILE.png] [--dpi 300] [--linear-y] [--log-x]

Without --series: one line per controller when the rows hold several controllers (a controller
axis, or a case axis that sets `controller`), one per value of each other axis that varies beside
--x. Controllers keep the colour and line style of every figure (figure_style.py). Runs with status
"error" have no metrics: they are counted in the legend; runs that fell are drawn hollow, runs
stopped at a limit (status lift-off, slip, impact-slip, no-lift-off, actuator-limit, joint-limit) as crosses.
Statuses: docs/experiments.md ("Results"). Every problem (a bad option, a malformed results line,
an unwritable --out) is one line on stderr and exit status 2.
"""
import argparse
import json
import os
import re
import sys
import textwrap

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figure_style as fs  # noqa: E402  (matplotlib itself is imported once the options are checked)

UNITS = {"rms_error": "rad", "max_abs_error": "rad", "worst_rms_error": "rad", "peak_abs_torque": "N m",
         "end_time": "s", "fall_time": "s", "rms_gamma": r"$\mathrm{rad/s^2}$",
         "rms_gamma_minus_gamma_hat": r"$\mathrm{rad/s^2}$",
         "contact.min_normal_force": "N", "contact.min_normal_force_time": "s", "contact.peak_friction_ratio": "-",
         "contact.peak_friction_ratio_time": "s", "contact.first_violation_time": "s"}
# How a metric reads on the y axis ({j}: the joint of NAME[qJ]).
METRIC_NAMES = {
    "worst_rms_error": "RMS tracking error of the worst joint",
    "rms_error": r"RMS error $\mathrm{{RMS}}(q_{{{j}}} - q_{{{j}}}^{{\mathrm{{d}}}})$",
    "max_abs_error": r"max error $\max|q_{{{j}}} - q_{{{j}}}^{{\mathrm{{d}}}}|$",
    "peak_abs_torque": r"peak torque $\max|\tau_{{{j}}}|$",
    "rms_gamma": r"$\mathrm{{RMS}}(\Gamma_{{{j}}})$",
    "rms_gamma_minus_gamma_hat": r"$\mathrm{{RMS}}(\Gamma_{{{j}}} - \hat{{\Gamma}}_{{{j}}})$",
    "steps_completed": "steps completed",
    "end_time": "end time",
    "fall_time": "fall time",
    "contact.min_normal_force": r"min normal force $F_y$",
    "contact.peak_friction_ratio": r"peak friction ratio $|F_x|/F_y$",
}
# How a parameter reads on the x axis.
PARAMETER_NAMES = {"alpha": r"model uncertainty $\alpha$", "beta": r"disturbance scale $\beta$",
                   "gain_scale": r"gain scale $s$", "sample_period": r"sample period $T_s$ (s)",
                   "friction_coefficient": r"friction coefficient $\mu$", "duration": "duration (s)"}
# Statuses of a run that a limit stopped: the stance contact's (contact_limits = "stop"), an
# actuator's or a joint's (actuator_limits, joint_limits = "stop").
CONTACT_STATUSES = ("lift-off", "slip", "impact-slip", "no-lift-off", "actuator-limit", "joint-limit")


class PlotError(Exception):
    pass


def fail(message):
    raise PlotError(message)


def load(path):
    results = os.path.join(path, "results.jsonl") if os.path.isdir(path) else path
    rows = []
    try:
        with open(results) as f:
            for number, line in enumerate(f, 1):
                if not line.endswith("\n"):  # a partial last line is an interrupted write, not a row
                    continue
                if not line.strip():
                    continue
                try:
                    row = json.loads(line)
                except ValueError as e:
                    fail(f"{results}:{number}: not a JSON row ({e})")
                if not isinstance(row, dict) or not isinstance(row.get("parameters"), dict) or "status" not in row:
                    fail(f"{results}:{number}: not a sweep result row (needs an object with 'parameters' and 'status')")
                rows.append(row)
    except OSError as e:
        fail(f"cannot read {results}: {e.strerror or e}")
    axes = None
    meta = os.path.join(path, "sweep.json") if os.path.isdir(path) else None
    if meta and os.path.exists(meta):
        try:
            with open(meta) as f:
                axes = [a["name"] for a in json.load(f)["axes"]]
        except (OSError, ValueError, KeyError, TypeError) as e:
            fail(f"{meta}: not a sweep description ({e})")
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
        if v is not None and not isinstance(v, (int, float)):
            fail(f"--metric '{metric}' is not a number")
        return float(v) if v is not None else None
    if not isinstance(v, list):
        fail(f"--metric '{metric}': '{name}' is not per joint; use --metric {name}")
    j = int(joint)
    # Lists of n-1 are the actuated joints q1.., lists of n are q0.. (peak_abs_torque): the
    # rows' stance-toe metric tells which.
    offset = 0 if name == "peak_abs_torque" else 1
    if not 0 <= j - offset < len(v):
        fail(f"--metric '{metric}': joint q{j} is not in this metric")
    return float(v[j - offset])


def metric_label(metric):
    m = re.fullmatch(r"([a-z_.]+?)(?:\[q(\d)\])?", metric)
    name, joint = (m.group(1), m.group(2)) if m else (metric, None)
    text = METRIC_NAMES.get(name)
    if text is None:
        text = metric.replace("$", r"\$")
    elif "{j}" in text or "{{" in text:
        text = text.format(j=joint if joint is not None else "j")
    unit = UNITS.get(name)
    return text + (f" ({unit})" if unit else "")


def scalar(v):
    return isinstance(v, (int, float, str, bool))


def number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def output_stem(a, results, x):
    if a.out:
        stem, ext = os.path.splitext(a.out)
        if ext.lower() not in (".png", ".pdf", ".svg"):
            fail(f"--out '{a.out}': expected a .png, .pdf or .svg file name (the PNG, PDF and SVG are all written)")
        return stem
    directory = a.input if os.path.isdir(a.input) else os.path.dirname(os.path.abspath(results))
    return os.path.join(directory, re.sub(r"[^A-Za-z0-9_.-]+", "_", f"{a.metric}_vs_{x}"))


def check_writable(stem, given):
    directory = os.path.dirname(os.path.abspath(stem)) or "."
    what = f"--out '{given}'" if given else f"'{stem}.png'"
    if not os.path.isdir(directory):
        fail(f"cannot write {what}: directory '{directory}' does not exist")
    for ext in fs.FORMATS:
        path = f"{stem}.{ext}"
        if os.path.isdir(path):
            fail(f"cannot write {what}: '{path}' is a directory")
        existed = os.path.exists(path)
        try:
            with open(path, "ab"):
                pass
        except OSError as e:
            fail(f"cannot write {what}: {path}: {e.strerror or e}")
        if not existed:
            os.remove(path)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("input")
    p.add_argument("--x")
    p.add_argument("--series")
    p.add_argument("--metric", default="worst_rms_error")
    p.add_argument("--out", help="FILE.png (FILE.pdf and FILE.svg are written beside it)")
    p.add_argument("--dpi", type=int, default=fs.DPI)
    p.add_argument("--linear-y", action="store_true")
    p.add_argument("--log-x", action="store_true")
    a = p.parse_args(argv)
    if not 30 <= a.dpi <= 1200:
        fail(f"--dpi {a.dpi}: expected 30 .. 1200")

    rows, axes, results = load(a.input)
    parameters = list(rows[0]["parameters"])
    names = axes or parameters
    # The values of a parameter over all rows (JSON text, so lists and numbers compare alike).
    def values(n):
        return {json.dumps(r["parameters"].get(n)) for r in rows}
    varying = [n for n in names if scalar(rows[0]["parameters"].get(n, "")) and len(values(n)) > 1]
    numeric = [n for n in varying if all(number(r["parameters"].get(n)) for r in rows)]
    if a.x is not None:
        x = a.x
        if any(x not in r["parameters"] for r in rows):
            fail(f"--x '{x}' is not a parameter of every row; parameters: {', '.join(parameters)}")
        if not all(number(r["parameters"][x]) for r in rows):
            texts = sorted({str(r["parameters"][x]) for r in rows})
            fail(f"--x '{x}' is not numeric (values {', '.join(texts[:5])}{', ...' if len(texts) > 5 else ''}); "
                 f"give a numeric parameter as --x" + (f" ({', '.join(numeric)})" if numeric else "")
                 + (f" and '{x}' as --series" if x == "controller" or len(texts) > 1 else ""))
    else:
        x = next(iter(numeric), None)
        if x is None:
            fail("no numeric parameter varies in these rows; give --x")
    controllers = [] if x == "controller" else list(dict.fromkeys(str(r["parameters"].get("controller")) for r in rows
                                                                 if "controller" in r["parameters"]))
    others = [n for n in varying if n != x and n != "controller"]
    # A case axis that sets x too (alpha and beta of one `uncertainty` case) is x, not a series.
    others = [n for n in others if not all(
        json.dumps(r["parameters"].get(n)) == json.dumps(s["parameters"].get(n))
        for r in rows for s in rows if r["parameters"][x] == s["parameters"][x])]
    if a.series:
        series_keys = [a.series]
        if any(a.series not in r["parameters"] for r in rows):
            fail(f"--series '{a.series}' is not a parameter of every row; parameters: {', '.join(parameters)}")
        # Another varying axis would put two rows at one point of a line, joined as a zigzag.
        hidden = [n for n in others + (["controller"] if len(controllers) > 1 else []) if n != a.series]
        if hidden:
            fail(f"--series '{a.series}' leaves {', '.join(hidden)} varying too (two rows at one point of a line); "
                 f"leave --series out for one line per value of every other axis")
    else:
        series_keys = (["controller"] if len(controllers) > 1 else []) + others

    groups = {}
    for r in rows:
        # A controller is named by itself; another axis as key=value beside it.
        label = ", ".join(f"{k}={r['parameters'][k]}" if len(series_keys) > 1 and k != "controller"
                          else str(r["parameters"][k]) for k in series_keys) or a.metric
        groups.setdefault(label, []).append(r)
    # Colours and line styles: a controller's own when the series are controllers (or include them).
    by_controller = "controller" in series_keys
    names_for_style = controllers if by_controller else list(groups)
    styles = fs.styles_for(names_for_style)
    generic = fs.styles_for([f"series {k}" for k in range(len(groups))])
    variants = ("-", (0, (4.0, 2.0)), (0, (1.0, 1.5)), (0, (6.0, 1.5, 1.0, 1.5)))

    stem = output_stem(a, results, x)
    check_writable(stem, a.out)

    fs.apply()  # imports matplotlib with the Agg backend
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    fig, ax = plt.subplots(figsize=(5.5, 3.6))
    log_y = not a.linear_y

    def series_points(group):
        points = sorted((float(r["parameters"][x]), metric_value(r, a.metric), r["status"]) for r in group
                        if r["status"] != "error")
        return [(px, py, s) for px, py, s in points if py is not None and not (log_y and py <= 0)]

    # Series with the same values at every point would hide one another: they are drawn as nested
    # rings (the first largest) and named under the plot.
    coincident = {}
    for label, group in groups.items():
        key = tuple((px, py) for px, py, _ in series_points(group))
        coincident.setdefault(key, []).append(label)
    ring = {label: (len(same) - 1 - m, len(same)) for same in coincident.values() if len(same) > 1
            for m, label in enumerate(same)}
    seen = {}
    for k, (label, group) in enumerate(groups.items()):
        if by_controller:
            c = str(group[0]["parameters"].get("controller"))
            style = dict(styles[c])
            n = seen.get(c, 0)
            seen[c] = n + 1
            if n:  # a second series of one controller (another value of a further axis)
                style["linestyle"] = variants[n % len(variants)]
        else:
            style = dict(styles.get(label) if label in fs.CONTROLLERS else generic[f"series {k}"])
        points = series_points(group)
        errors = sum(r["status"] == "error" for r in group)
        text = label + (f" ({errors} error{'s' if errors > 1 else ''})" if errors else "")
        marker = style.pop("marker", "o")
        ax.plot([q[0] for q in points], [q[1] for q in points], **fs.line_kwargs(style), label=text)
        colour = style["color"]
        outer, rings = ring.get(label, (0, 1))
        size = 3.5 + 2.8 * outer  # a coincident series' ring grows by its place in the group
        for px, py, s in points:
            if s in CONTACT_STATUSES:
                ax.plot(px, py, "x", color=colour, ms=5 + 2.8 * outer, zorder=style["zorder"] + 1)
            else:
                hollow = s == "fell" or outer > 0
                ax.plot(px, py, marker, color=colour, mfc="none" if hollow else colour, ms=size,
                        mew=1.0 if outer else None, zorder=style["zorder"] + 1 + rings - outer)
    if log_y:
        ax.set_yscale("log")
    if a.log_x:
        ax.set_xscale("log")
        # Few decades: label the swept values themselves rather than powers of ten.
        ax.set_xticks(sorted({float(r["parameters"][x]) for r in rows}))
        ax.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.set_xlabel(PARAMETER_NAMES.get(x, x.replace("$", r"\$")))
    ax.set_ylabel(metric_label(a.metric))
    ax.grid(True, which="both", alpha=0.3)
    fig.suptitle(f"{len(rows)} runs; filled: ok, hollow: fell, $\\times$: stopped at a contact limit", fontsize=8)
    same = [" = ".join(s) for s in coincident.values() if len(s) > 1]
    if same:
        ax.text(0.0, -0.22, textwrap.fill("the same values at every point (nested rings): " + "; ".join(same), 95),
                transform=ax.transAxes, fontsize=7, va="top", ha="left")
    fig.tight_layout()
    fs.figure_legend(fig, [ax])
    try:
        files = fs.save(fig, os.path.dirname(os.path.abspath(stem)), os.path.basename(stem), dpi=a.dpi)
    except OSError as e:
        fail(f"cannot write {a.out or stem + '.png'}: {e.strerror or e}")
    written = ", ".join(os.path.join(os.path.dirname(stem), files[f]) for f in fs.FORMATS)
    print(f"sweep plot: {len(groups)} line{'s' if len(groups) > 1 else ''} ({'; '.join(groups)}) of {a.metric} "
          f"against {x}" + (f" (the same values at every point: {'; '.join(same)})" if same else "") +
          f"; wrote {written}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except PlotError as e:
        print(f"sweep plot: {e}", file=sys.stderr)
        sys.exit(2)
    except Exception as e:  # noqa: BLE001  (never a traceback: one line and the cause)
        print(f"sweep plot: unexpected error: {type(e).__name__}: {e}", file=sys.stderr)
        sys.exit(2)
