#!/usr/bin/python3
"""Figures of `biped reproduce` (the paper's Figs. 5-9 and the stance toe), drawn from the runs'
timeseries.csv files (columns: experiments/engine/scenario_runner.cpp, writeRunOutputs).

Writes each figure as PNG (--dpi, default 300), PDF and SVG into --out, and a manifest
figures.json (per figure: `file`, the PNG; `pdf`, `svg`, the vector files; `caption`, in order),
which the report reads, so the figure list lives in one place. The look (fonts, one colour and
line style per controller, the reference's band, one legend per figure, the clipping of impact
spikes) comes from figure_style.py.

usage: plot_reproduction.py --out DIR --run NAME=CSV [--run NAME=CSV ...] [--network NAME ...] [--dpi N]
                            [--formats png,pdf,svg] [--friction-coefficient MU] [--min-normal-force N]
                            [--phase c0,c1,... --orbit CSV]   (a gait for the zero dynamics)
"""
import argparse
import csv
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figure_style as fs  # noqa: E402
from atomic_output import write_text  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")  # files only, no display
import matplotlib.lines as mlines  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

TIME = r"time $t$ (s)"
RAD_S2 = r"$\mathrm{rad/s^2}$"
NM = "N m"


def load(path):
    """Numeric columns of a timeseries.csv or timeseries.h5 (record_format = "hdf5", read with
    h5py) by name (the text column `stance` is skipped)."""
    if path.endswith(".h5"):
        import h5py  # Debian's python3-h5py; only for HDF5 time series

        with h5py.File(path, "r") as f:
            return {name: np.asarray(f[name], dtype=float) for name in f if name != "stance"}
    with open(path, newline="") as f:
        header = next(csv.reader(f))
    numeric = [i for i, name in enumerate(header) if name != "stance"]
    # An empty cell is a quantity the controller does not have (Gamma_hat without an observer): NaN.
    data = np.genfromtxt(path, delimiter=",", skip_header=1, usecols=numeric, filling_values=np.nan, ndmin=2)
    return {header[i]: data[:, k] for k, i in enumerate(numeric)}


def actuated_toe(run):
    """A run whose stance toe took a moment (stance_toe = "actuated"); with the paper's passive toe tau0 = 0."""
    return bool(np.any(run["tau0"] != 0))


def exchange_times(run):
    """Times of the stance exchanges (touchdowns): where the step column changes."""
    return run["time"][1:][np.diff(run["step"]) != 0]


def any_exchange(runs):
    return any(len(exchange_times(r)) for r in runs.values())


def mark_exchanges(axes, runs, styles):
    """A thin vertical line per touchdown of each run, in the run's colour, so that the jumps of
    the stance-relative angles at an exchange read as such."""
    axes = list(axes)  # axes.flat is an iterator: used once per line
    for name, r in runs.items():
        for t in exchange_times(r):
            for ax in axes:
                ax.axvline(t, color=styles[name]["color"], lw=0.5, ls="-", alpha=0.35, zorder=0)


def exchange_handle():
    return mlines.Line2D([], [], color="0.5", lw=0.5, alpha=0.6), "touchdown (stance exchange; the controller's colour)"


def clipped_handle():
    return (mlines.Line2D([], [], color="0.6", marker="^", ls="none", ms=4.5, markeredgecolor="black",
                          markeredgewidth=0.4),
            "clipped extreme at the axis edge (value in the panel's note)")


LIMIT_STYLE = {"color": "0.35", "linewidth": 0.8, "linestyle": (0, (5.0, 2.5)), "zorder": 2}


def limit_handle():
    return mlines.Line2D([], [], **LIMIT_STYLE), "torque limit of the robot file"


def same_reference(runs, column):
    first = next(iter(runs.values()))[column]
    return all(r[column].shape == first.shape and np.allclose(r[column], first, rtol=0, atol=1e-12) for r in runs.values())


def actuated_joints(runs):
    """The actuated joints 1..n-1 of the robot, from the columns q0, q1, ... of the first run."""
    first = next(iter(runs.values()))
    n = 0
    while f"q{n}" in first:
        n += 1
    return list(range(1, n))


def halves(joints):
    """The actuated joints split in two figures like the paper's (q1..q4 and q5..q8 of nine)."""
    k = (len(joints) + 1) // 2
    return [joints[:k], joints[k:]] if len(joints) > 1 else [joints]


def span(joints):
    return f"q{joints[0]}-q{joints[-1]}", f"q{joints[0]}..q{joints[-1]}"


def math_span(joints):
    return rf"$q_{{{joints[0]}}}\ldots q_{{{joints[-1]}}}$"


def plot_reference(ax, runs, column, styles, symbol):
    """The planned angle as a wide pale band: once when every run has the same plan, else per run
    in the run's colour."""
    if same_reference(runs, column):
        first = next(iter(runs.values()))
        ax.plot(first["time"], first[column], **fs.REFERENCE, label=f"desired {symbol}")
    else:
        for k, (name, r) in enumerate(runs.items()):
            ax.plot(r["time"], r[column], **dict(fs.REFERENCE, color=styles[name]["color"], alpha=0.3),
                    label=f"desired {symbol} (band in the controller's colour)" if k == 0 else "_desired")


def plot_runs(ax, runs, column, styles):
    for name, r in runs.items():
        ax.plot(r["time"], r[column], **fs.line_kwargs(styles[name]), label=name)


def finish(fig, axes, title, extra=(), ncol=None):
    fig.suptitle(title)
    fig.tight_layout()
    fs.figure_legend(fig, axes, ncol=ncol, extra=extra)
    return fig


def joint_figure(runs, joints, styles, title):
    fig, axes = plt.subplots(len(joints), 2, figsize=(7.2, 1.75 * len(joints) + 0.4), sharex=True, squeeze=False)
    for row, j in enumerate(joints):
        ax_q, ax_e = axes[row]
        plot_reference(ax_q, runs, f"q_d{j}", styles, r"$q^{\mathrm{d}}$")
        plot_runs(ax_q, runs, f"q{j}", styles)
        plot_runs(ax_e, runs, f"error{j}", styles)
        ax_q.set_ylabel(rf"$q_{{{j}}}$ (rad)")
        ax_e.set_ylabel(rf"$q_{{{j}}} - q_{{{j}}}^{{\mathrm{{d}}}}$ (rad)")
        ax_e.ticklabel_format(axis="y", style="sci", scilimits=(-2, 2))
    mark_exchanges(axes.flat, runs, styles)
    axes[0][0].set_title("joint angle: actual and desired", loc="left")
    axes[0][1].set_title("tracking error", loc="left")
    for ax in axes[-1]:
        ax.set_xlabel(TIME)
    return finish(fig, axes.flat, title, [exchange_handle()] if any_exchange(runs) else ())


def network_figure(run, name, joints, style):
    fig, axes = plt.subplots(len(joints), 2, figsize=(7.2, 1.75 * len(joints) + 0.4), sharex=True, squeeze=False)
    clipped = False
    for row, j in enumerate(joints):
        ax_g, ax_w = axes[row]
        ax_g.plot(run["time"], run[f"Gamma{j}"], **fs.TRUTH, label=r"true uncertainty $\Gamma_l$")
        ax_g.plot(run["time"], run[f"Gamma_hat{j}"], **fs.line_kwargs(style),
                  label=rf"SRWNN output $\hat{{\Gamma}}_l$ ({name})")
        clipped |= fs.clip_spikes(ax_g, [("true", run["time"], run[f"Gamma{j}"], "black"),
                                         ("estimate", run["time"], run[f"Gamma_hat{j}"], style["color"])],
                                  RAD_S2)
        ax_g.set_ylabel(rf"$\Gamma_{{{j}}}$, $\hat{{\Gamma}}_{{{j}}}$ ({RAD_S2})")
        ax_w.plot(run["time"], run[f"W_norm{j}"], **fs.line_kwargs(style), label="_w")
        ax_w.set_ylabel(rf"$\Vert\hat{{W}}_{{{j}}}\Vert$ (-)")
        ax_w.ticklabel_format(axis="y", useOffset=False)  # the norms barely move: show their values
    mark_exchanges(axes.flat, {name: run}, {name: style})
    axes[0][0].set_title(r"uncertainty: true $\Gamma$ and estimated $\hat{\Gamma}$", loc="left")
    axes[0][1].set_title(r"norm of the weight vector $\Vert\hat{W}\Vert$", loc="left")
    for ax in axes[-1]:
        ax.set_xlabel(TIME)
    extra = ([exchange_handle()] if len(exchange_times(run)) else []) + ([clipped_handle()] if clipped else [])
    return finish(fig, axes.flat, f"{name}: SRWNN outputs and weight norms, {math_span(joints)}", extra)


def torque_figure(runs, styles, limits=None):
    """tau1..tau8, and the stance-toe moment tau0 first when a run's toe is actuated; impact
    spikes clipped (figure_style.clip_spikes); +-limit as dashed lines where the robot file gives
    joint j a torque limit (limits[j], None where it gives none)."""
    actuated = [name for name, r in runs.items() if actuated_toe(r)]
    joints = ([0] if actuated else []) + actuated_joints(runs)
    rows = (len(joints) + 1) // 2
    fig, axes = plt.subplots(rows, 2, figsize=(7.2, 1.6 * rows + 0.4), sharex=True, squeeze=False)
    clipped = shown = False
    for k, j in enumerate(joints):
        ax = axes[k // 2][k % 2]
        plot_runs(ax, runs, f"tau{j}", styles)
        clipped |= fs.clip_spikes(ax, [(n, r["time"], r[f"tau{j}"], styles[n]["color"]) for n, r in runs.items()], NM)
        if limits and j < len(limits) and limits[j] is not None:
            for sign in (1, -1):
                ax.axhline(sign * limits[j], **LIMIT_STYLE)
            shown = True
        ax.set_ylabel(rf"$\tau_{{{j}}}$ ({NM})" if j else rf"toe moment $\tau_0$ ({NM})")
    for ax in axes.flat[len(joints):]:
        ax.set_visible(False)
    for ax in axes.flat[len(joints) - 2:len(joints)]:
        ax.xaxis.set_tick_params(labelbottom=True)
        ax.set_xlabel(TIME)
    mark_exchanges(axes.flat[:len(joints)], runs, styles)
    last = joints[-1]
    if not actuated:
        title = rf"control torques $\tau_1\ldots\tau_{{{last}}}$ ($\tau_0 = 0$: the stance toe is passive)"
    elif len(actuated) == len(runs):
        title = rf"stance-toe moment $\tau_0$ (actuated toe) and control torques $\tau_1\ldots\tau_{{{last}}}$"
    else:
        title = rf"control torques $\tau_1\ldots\tau_{{{last}}}$, and $\tau_0$ (stance toe actuated in {', '.join(actuated)})"
    extra = (([exchange_handle()] if any_exchange(runs) else []) + ([clipped_handle()] if clipped else [])
             + ([limit_handle()] if shown else []))
    return finish(fig, list(axes.flat)[:len(joints)], title, extra)


def stance_toe_figure(runs, styles):
    fig, ax = plt.subplots(figsize=(5.5, 2.8))
    plot_reference(ax, runs, "q_d0", styles, r"$q_0^{\mathrm{d}}$")
    plot_runs(ax, runs, "q0", styles)
    mark_exchanges([ax], runs, styles)
    ax.set_xlabel(TIME)
    ax.set_ylabel(r"$q_0$ (rad)")
    return finish(fig, [ax], rf"stance-toe angle $q_0$ ({toe_kind(runs)}): planned and actual",
                  [exchange_handle()] if any_exchange(runs) else ())


def contact_figure(runs, styles, mu, min_normal_force):
    """The ground's force on the stance contact (contact_fx_N, contact_fy_N) and the friction ratio
    |F_x|/F_y it needs (where F_y > 0), against the scenario's limits; impact spikes clipped."""
    fig, (ax_y, ax_x, ax_r) = plt.subplots(3, 1, figsize=(7.2, 6.0), sharex=True)
    peak = 0.0
    clipped = False
    for ax, column in ((ax_y, "contact_fy_N"), (ax_x, "contact_fx_N")):
        plot_runs(ax, runs, column, styles)
        clipped |= fs.clip_spikes(ax, [(n, r["time"], r[column], styles[n]["color"]) for n, r in runs.items()], "N")
    for name, r in runs.items():
        fy = r["contact_fy_N"]
        ratio = np.full(fy.shape, np.nan)
        up = fy > 0
        ratio[up] = np.abs(r["contact_fx_N"][up]) / fy[up]
        peak = max(peak, float(np.max(ratio[up]))) if np.any(up) else peak
        ax_r.plot(r["time"], ratio, **fs.line_kwargs(styles[name]), label=name)
    ax_y.axhline(min_normal_force, **fs.LIMIT, label=f"min normal force {min_normal_force:g} N")
    ax_r.axhline(mu, **fs.LIMIT, label=rf"friction coefficient $\mu = {mu:g}$")
    ax_y.set_ylabel(r"normal force $F_y$ (N)")
    ax_x.set_ylabel(r"tangential force $F_x$ (N)")
    ax_r.set_ylabel(r"$|F_x| / F_y$ (where $F_y > 0$)")
    if peak > 10 * mu:  # a ratio near F_y = 0 dwarfs the rest
        ax_r.set_yscale("log")
    ax_r.set_xlabel(TIME)
    mark_exchanges([ax_y, ax_x, ax_r], runs, styles)
    extra = ([exchange_handle()] if any_exchange(runs) else []) + ([clipped_handle()] if clipped else [])
    return finish(fig, [ax_y, ax_x, ax_r],
                  r"stance contact: the ground's force $F = \sum_i m_i a_i + m g$ and the friction it needs", extra)


def phase_of(run, c):
    """theta = c q and thetadot = c qdot of a run (the gait's phase variable)."""
    theta = sum(cj * run[f"q{j}"] for j, cj in enumerate(c))
    thetadot = sum(cj * run[f"qdot{j}"] for j, cj in enumerate(c))
    return theta, thetadot


def phase_portrait_figure(runs, styles, c, orbit):
    """The zero dynamics' phase plane: every run's (theta, thetadot) over all its steps against the
    designed periodic orbit (one step from theta+ to theta-, the jump at the impact closing it)."""
    fig, ax = plt.subplots(figsize=(5.5, 4.0))
    ax.plot(orbit["theta"], orbit["thetadot"], **fs.REFERENCE, label="designed orbit (one step)")
    ax.plot([orbit["theta"][-1], orbit["theta"][0]], [orbit["thetadot"][-1], orbit["thetadot"][0]], **fs.LIMIT,
            label="impact (the jump to the next step)")
    for name, r in runs.items():
        theta, thetadot = phase_of(r, c)
        ax.plot(theta, thetadot, **fs.line_kwargs(styles[name], linewidth=0.8 * styles[name]["linewidth"]), label=name)
    ax.set_xlabel(r"phase $\theta = c\,q$ (rad)")
    ax.set_ylabel(r"$\dot{\theta}$ (rad/s)")
    return finish(fig, [ax], "hybrid zero dynamics: phase portrait of the walk against the periodic orbit")


def poincare_figure(runs, styles, c, orbit):
    """The Poincare section just after each impact: thetadot+ of step k against the fixed point's,
    and the distance to it (log scale: a straight line of slope log(delta^2) when it converges)."""
    fig, (ax_v, ax_d) = plt.subplots(1, 2, figsize=(7.2, 3.2))
    fixed = orbit["thetadot"][0]
    ax_v.axhline(fixed, **fs.LIMIT, label=rf"fixed point $\dot{{\theta}}^* = {fixed:.4g}$ rad/s")
    for name, r in runs.items():
        _, thetadot = phase_of(r, c)
        steps = r["step"].astype(int)
        firsts = np.r_[0, np.nonzero(np.diff(steps))[0] + 1]  # the first sample of every step
        k = steps[firsts]
        kw = fs.line_kwargs(styles[name], marker=styles[name]["marker"], ms=3)
        ax_v.plot(k, thetadot[firsts], **kw, label=name)
        distance = np.abs(thetadot[firsts] - fixed)
        ax_d.semilogy(k, np.maximum(distance, 1e-12), **kw, label=name)
    ax_v.ticklabel_format(axis="y", useOffset=False)  # the rates themselves, not an offset
    ax_v.set_xlabel("step $k$")
    ax_v.set_ylabel(r"$\dot{\theta}^+$ just after the impact (rad/s)")
    ax_d.set_xlabel("step $k$")
    ax_d.set_ylabel(r"$|\dot{\theta}^+ - \dot{\theta}^*|$ (rad/s)")
    return finish(fig, [ax_v, ax_d], "Poincaré iterates: the post-impact phase rate, step by step")


def toe_kind(runs):
    actuated = [name for name, r in runs.items() if actuated_toe(r)]
    if not actuated:
        return "passive"
    return "actuated" if len(actuated) == len(runs) else f"actuated in {', '.join(actuated)}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, help="directory for the figure files and figures.json")
    parser.add_argument("--run", action="append", required=True, metavar="NAME=CSV", help="a run's timeseries.csv")
    parser.add_argument("--network", action="append", default=[], metavar="NAME", help="a run whose controller has SRWNNs")
    parser.add_argument("--dpi", type=int, default=fs.DPI, help=f"resolution of the PNG files (default {fs.DPI})")
    parser.add_argument("--formats", default=",".join(fs.FORMATS),
                        help="comma-separated output formats; png is always written (default png,pdf,svg)")
    parser.add_argument("--friction-coefficient", type=float, default=0.6, help="the scenario's mu (line in the contact figure)")
    parser.add_argument("--min-normal-force", type=float, default=0.0, help="the scenario's min_normal_force, N")
    parser.add_argument("--phase", help="c of the phase variable theta = c q, comma-separated (a gait for the zero dynamics)")
    parser.add_argument("--orbit", help="CSV of the designed orbit over one step (columns theta, thetadot)")
    parser.add_argument("--torque-limits", help="N m per joint 0..n-1, comma-separated, 'none' where the robot file "
                        "gives none (dashed lines in the torque figure)")
    a = parser.parse_args()
    if bool(a.phase) != bool(a.orbit):
        parser.error("--phase and --orbit go together")
    limits = None
    if a.torque_limits:
        try:
            limits = [None if v == "none" else float(v) for v in a.torque_limits.split(",")]
        except ValueError:
            parser.error(f"--torque-limits '{a.torque_limits}': numbers or 'none', comma-separated")
    formats = ["png"] + [f for f in a.formats.split(",") if f and f != "png"]
    for f in formats:
        if f not in fs.FORMATS:
            parser.error(f"--formats: unknown format '{f}'; valid: {', '.join(fs.FORMATS)}")

    fs.apply()
    runs = {}
    for spec in a.run:
        name, sep, path = spec.partition("=")
        if not sep or not name or not path:
            parser.error(f"--run '{spec}': expected NAME=CSV")
        runs[name] = load(path)
    for name in a.network:
        if name not in runs:
            parser.error(f"--network '{name}': no --run of that name")
    styles = fs.styles_for(list(runs))  # one style per controller for every figure of the run
    names = ", ".join(runs)

    os.makedirs(a.out, exist_ok=True)
    manifest = []

    def save(fig, stem, caption):
        files = fs.save(fig, a.out, stem, dpi=a.dpi, formats=formats)
        entry = {"file": files["png"]}
        entry.update({f: files[f] for f in formats if f != "png"})
        entry["caption"] = caption
        manifest.append(entry)

    joints = actuated_joints(runs)
    for fig, part in zip((5, 6), halves(joints)):
        file_span, text_span = span(part)
        save(joint_figure(runs, part, styles, f"joint angles and tracking errors {math_span(part)} ({names})"),
             f"fig{fig}_joints_{file_span}",
             f"Fig. {fig} equivalent: joint angles {text_span}, actual ({names}) against desired, and their tracking errors")
    for name in a.network:
        for fig, part in zip((7, 8), halves(joints)):
            file_span, text_span = span(part)
            save(network_figure(runs[name], name, part, styles[name]), f"fig{fig}_srwnn_{file_span}_{name}",
                 f"Fig. {fig} equivalent ({name}): SRWNN outputs Gamma_hat against the true uncertainty Gamma, and "
                 f"||W_hat||, networks {part[0]}..{part[-1]}")
    save(torque_figure(runs, styles, limits), "fig9_torques",
         f"Fig. 9 equivalent: control torques tau1..tau{joints[-1]} ({names})"
         + ("" if toe_kind(runs) == "passive" else f", and the stance-toe moment tau0 ({toe_kind(runs)} toe)"))
    save(stance_toe_figure(runs, styles), "stance_toe",
         f"The stance-toe angle q0 ({toe_kind(runs)} toe), planned against actual (the paper shows none)")
    if all("contact_fx_N" in r and "contact_fy_N" in r for r in runs.values()):
        save(contact_figure(runs, styles, a.friction_coefficient, a.min_normal_force), "contact_force",
             f"The ground's force on the stance contact ({names}) and the friction ratio |F_x|/F_y it needs, against "
             f"mu = {a.friction_coefficient:g} and the min normal force {a.min_normal_force:g} N (the paper shows none)")

    if a.phase:
        c = [float(x) for x in a.phase.split(",")]
        orbit = load(a.orbit)
        save(phase_portrait_figure(runs, styles, c, orbit), "phase_portrait",
             f"The zero dynamics' phase plane: (theta, thetadot) of every step ({names}) against the designed periodic "
             f"orbit (the paper shows none)")
        save(poincare_figure(runs, styles, c, orbit), "poincare_iterates",
             f"Poincare iterates: the phase rate just after each impact ({names}) and its distance to the fixed point")

    write_text(os.path.join(a.out, "figures.json"), json.dumps(manifest, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
