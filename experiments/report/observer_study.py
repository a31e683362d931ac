#!/usr/bin/python3
"""The observer study's summary (docs/experiments.md, "Observer study"): reads the results of the
study's sweeps (experiments/sweeps/observer_*.toml) and writes a figure and the tables.

    /usr/bin/python3 experiments/report/observer_study.py STUDY_DIR

STUDY_DIR holds the sweeps' output directories, as scripts/reproduce.sh writes them: lambda/,
options/, rabbit-walk/, nine-link-walk/ (a missing one is skipped). Writes STUDY_DIR/observer_study.md
(per lambda and normalization: worst-joint RMS error, the range of RMS(Gamma - Gamma_hat)/RMS(Gamma)
over the joints, the largest weight norm, and how the runs ended) and STUDY_DIR/observer_study.png
(those metrics against lambda, one line per robust modification and normalization).

How a run ended: "diverged" is status error (a joint above max_joint_speed); "chatters" is a
single-support run that finished but whose torques asked the ground for a friction ratio above the
scenario's friction coefficient (contact_limits = "record": the floor could not have carried it);
"bounded" is the rest. A walk (contact_limits = "stop") either walks all its steps or stops with its
status (slip, fell, ...) at the step given.
"""
import argparse
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figure_style as fs  # noqa: E402  (the style of every figure of the project)
from atomic_output import atomic_path, write_text  # noqa: E402

SWEEPS = [("lambda", "single support (paper.toml, alpha = beta = 1)"),
          ("options", "single support, input_scaling x output_scale"),
          ("rabbit-walk", "RABBIT walk, 50 steps, alpha = beta = 1"),
          ("nine-link-walk", "nine-link walk, 50 steps, alpha = beta = 0.02")]
MU = 0.6  # friction_coefficient of every study scenario (the default)


def load(path):
    with open(os.path.join(path, "results.jsonl")) as f:
        return [json.loads(line) for line in f if line.endswith("\n")]


def p(row, key):
    return row["parameters"].get("controller." + key, row["parameters"].get(key))


def outcome(row, walk):
    m = row["metrics"] or {}
    if row["status"] == "error":
        return "diverged"
    if walk:
        return "walked" if row["status"] == "ok" else "stopped"
    return "chatters" if m.get("contact", {}).get("peak_friction_ratio", 0.0) > MU else "bounded"


def fmt(x, digits=2):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    return f"{x:.{digits}g}" if abs(x) < 1e4 else f"{x:.1e}"


def table(rows, walk, extra=()):
    keys = ["lambda"] + list(extra) + ["adaptation_normalization"]
    groups = {}
    for r in rows:
        groups.setdefault(tuple(p(r, k) for k in keys), []).append(r)
    header = keys + ["worst RMS error (rad)", "RMS(Gamma - Gamma_hat)/RMS(Gamma)", "max weight norm",
                     "steps walked" if walk else "runs", "how they ended"]
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for key in sorted(groups, key=lambda k: tuple((str(v) if not isinstance(v, (int, float)) else f"{v:020.6f}") for v in k)):
        rs = groups[key]
        ms = [r["metrics"] for r in rs if r["metrics"]]
        err = [m["worst_rms_error"] for m in ms]
        lo = [m["min_gamma_ratio"] for m in ms if m.get("min_gamma_ratio") is not None]
        hi = [m["max_gamma_ratio"] for m in ms if m.get("max_gamma_ratio") is not None]
        w = [m["peak_weight_norm"] if m.get("peak_weight_norm") is not None else math.inf for m in ms]
        ends = {}
        for r in rs:
            o = outcome(r, walk)
            if walk and o == "stopped":
                o = f"{r['status']} at step {r['metrics']['steps_completed']}" if r["metrics"] else r["status"]
            ends[o] = ends.get(o, 0) + 1
        steps = [m["steps_completed"] for m in ms]
        cells = [f"{v:g}" if isinstance(v, float) else str(v) for v in key]
        cells += [f"{fmt(min(err))}-{fmt(max(err))}" if err else "-",
                  f"{fmt(min(lo))}-{fmt(max(hi))}" if lo else "-",
                  fmt(max(w), 3) if w else "-",
                  (f"{min(steps)}-{max(steps)}" if walk else str(len(rs))),
                  ", ".join(f"{n} {o}" for o, n in sorted(ends.items()))]
        out.append("| " + " | ".join(cells) + " |")
    return "\n".join(out)


def main():
    a = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    a.add_argument("study_dir")
    args = a.parse_args()
    present = [(name, title) for name, title in SWEEPS if os.path.exists(os.path.join(args.study_dir, name, "results.jsonl"))]
    if not present:
        sys.exit(f"observer_study: no sweep results under {args.study_dir} (expected {', '.join(n for n, _ in SWEEPS)})")
    md = ["# Observer study", "",
          "Written by experiments/report/observer_study.py from the sweeps of experiments/sweeps/observer_*.toml. "
          "Ranges are over the runs of a row (gradient forms and robust modifications; the options sweep: "
          "truncated, sigma). 'chatters': finished, but the torques asked the ground for a friction ratio "
          f"above mu = {MU}; 'diverged': a joint above max_joint_speed (status error).", ""]
    metrics = [("worst_rms_error", "worst RMS error (rad)"),
               ("max_gamma_ratio", r"max $\mathrm{RMS}(\Gamma - \hat{\Gamma})\,/\,\mathrm{RMS}(\Gamma)$"),
               ("peak_weight_norm", r"max $\Vert\hat{W}\Vert$")]
    fs.apply()
    fig, axes = plt.subplots(len(present), len(metrics), figsize=(13, 3.2 * len(present)), squeeze=False)
    for i, (name, title) in enumerate(present):
        rows = load(os.path.join(args.study_dir, name))
        walk = "walk" in name
        extra = ("input_scaling", "output_scale") if name == "options" else ()
        md += [f"## {name}: {title}", "", table(rows, walk, extra), ""]
        series = {}
        for r in rows:
            if p(r, "derivative") == "recursive":
                continue  # indistinguishable from truncated at this scale (the tables have both)
            label = f"{p(r, 'robust_modification') or 'sigma'}, {p(r, 'adaptation_normalization')}"
            if extra:
                label = f"{p(r, 'input_scaling')}, s = {p(r, 'output_scale'):g}, {p(r, 'adaptation_normalization')}"
            series.setdefault(label, []).append(r)
        # One colour and dash pattern per series (the shared style's palette: distinct for every
        # series of a panel, however many), markers for the runs' outcomes.
        styles = fs.styles_for(sorted(series))
        for j, (metric, ylabel) in enumerate(metrics):
            ax = axes[i][j]
            for label, rs in sorted(series.items()):
                pts = sorted((p(r, "lambda"), r["metrics"][metric], outcome(r, walk)) for r in rs
                             if r["metrics"] and r["metrics"].get(metric) is not None)
                line, = ax.plot([q[0] for q in pts], [q[1] for q in pts], label=label,
                                **fs.line_kwargs(styles[label], linewidth=1.1))
                for x, y, o in pts:
                    style = {"bounded": "o", "walked": "o", "chatters": "^", "stopped": "x", "diverged": "s"}[o]
                    ax.plot(x, y, style, color=line.get_color(), ms=4, mfc="none" if o == "diverged" else line.get_color(),
                            zorder=6)
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xlabel("lambda")
            ax.set_ylabel(ylabel)
            ax.grid(True, which="both", lw=0.3)
            if j == 0:
                ax.set_title(title, loc="left")
        axes[i][-1].legend(loc="center left", bbox_to_anchor=(1.02, 0.5), handlelength=3.2)
    fig.text(0.01, 0.003, "markers: \u25cf bounded / walked all steps, \u25b2 chatters (friction ratio > \u03bc), "
             "\u00d7 walk stopped (slip), \u25a1 diverged (status error, metrics up to then)")
    fig.tight_layout(rect=(0, 0.02, 1, 1))
    png = os.path.join(args.study_dir, "observer_study.png")
    with atomic_path(png) as temporary:
        fig.savefig(temporary, dpi=150, format="png")
    write_text(os.path.join(args.study_dir, "observer_study.md"), "\n".join(md))
    print(f"observer_study: wrote {png} and {os.path.join(args.study_dir, 'observer_study.md')}")


if __name__ == "__main__":
    main()
