#!/usr/bin/python3
"""Figures of `biped reproduce` (the paper's Figs. 5-9 and the stance toe), drawn from the runs'
timeseries.csv files (columns: experiments/engine/scenario_runner.cpp, writeRunOutputs).

Writes PNG files into --out and a manifest figures.json (file and caption of each, in order),
which the report reads, so the figure list lives in one place.

usage: plot_reproduction.py --out DIR --run NAME=CSV [--run NAME=CSV ...] [--network NAME ...] [--dpi N]
                            [--friction-coefficient MU] [--min-normal-force N]
                            [--phase c0,c1,... --orbit CSV]   (a gait for the zero dynamics)
"""
import argparse
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

EXCHANGES_NOTE = "\ndotted: touchdowns (stance exchanges, where the stance-relative angles jump)"


def load(path):
    """Numeric columns of a timeseries.csv by name (the text column `stance` is skipped)."""
    with open(path, newline="") as f:
        header = next(csv.reader(f))
    numeric = [i for i, name in enumerate(header) if name != "stance"]
    data = np.loadtxt(path, delimiter=",", skiprows=1, usecols=numeric, ndmin=2)
    return {header[i]: data[:, k] for k, i in enumerate(numeric)}


def actuated_toe(run):
    """A run whose stance toe took a moment (stance_toe = "actuated"); with the paper's passive toe tau0 = 0."""
    return bool(np.any(run["tau0"] != 0))


def exchange_times(run):
    """Times of the stance exchanges (touchdowns): where the step column changes."""
    return run["time"][1:][np.diff(run["step"]) != 0]


def mark_exchanges(axes, runs, colours):
    """A dotted vertical line per touchdown of each run, so that the jumps of the stance-relative
    angles at an exchange read as such."""
    axes = list(axes)  # axes.flat is an iterator: used once per line
    for name, r in runs.items():
        for t in exchange_times(r):
            for ax in axes:
                ax.axvline(t, color=colours[name], lw=0.6, ls=":", alpha=0.7)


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


def plot_reference(ax, runs, column, colours):
    """The planned angle: once in black when every run has the same plan, else per run, dashed."""
    if same_reference(runs, column):
        first = next(iter(runs.values()))
        ax.plot(first["time"], first[column], "k--", lw=1.0, label="desired")
    else:
        for name, r in runs.items():
            ax.plot(r["time"], r[column], "--", lw=0.8, color=colours[name], label=f"desired ({name})")


def joint_figure(runs, joints, colours, title):
    fig, axes = plt.subplots(len(joints), 2, figsize=(11, 2.3 * len(joints)), sharex=True, squeeze=False)
    for row, j in enumerate(joints):
        ax_q, ax_e = axes[row]
        plot_reference(ax_q, runs, f"q_d{j}", colours)
        for name, r in runs.items():
            ax_q.plot(r["time"], r[f"q{j}"], lw=1.0, color=colours[name], label=name)
            ax_e.plot(r["time"], r[f"error{j}"], lw=1.0, color=colours[name], label=name)
        ax_q.set_ylabel(f"q{j} (rad)")
        ax_e.set_ylabel(f"q{j} - q_d{j} (rad)")
        ax_e.ticklabel_format(axis="y", style="sci", scilimits=(-2, 2))
        for ax in (ax_q, ax_e):
            ax.grid(alpha=0.3)
    mark_exchanges(axes.flat, runs, colours)
    axes[0][0].legend(fontsize=8, loc="best")
    axes[0][1].legend(fontsize=8, loc="best")
    axes[0][0].set_title("joint angle: actual and desired")
    axes[0][1].set_title("tracking error")
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    fig.suptitle(title + EXCHANGES_NOTE if any(len(exchange_times(r)) for r in runs.values()) else title)
    fig.tight_layout()
    return fig


def network_figure(run, name, joints, colour):
    fig, axes = plt.subplots(len(joints), 2, figsize=(11, 2.3 * len(joints)), sharex=True, squeeze=False)
    for row, j in enumerate(joints):
        ax_g, ax_w = axes[row]
        ax_g.plot(run["time"], run[f"Gamma{j}"], "k", lw=1.0, label=f"true Gamma{j}")
        ax_g.plot(run["time"], run[f"Gamma_hat{j}"], color=colour, lw=1.0, label=f"SRWNN{j} output Gamma_hat{j}")
        ax_g.set_ylabel(f"Gamma{j} (rad/s^2)")
        ax_g.legend(fontsize=7, loc="best")
        ax_w.plot(run["time"], run[f"W_norm{j}"], color=colour, lw=1.0)
        ax_w.set_ylabel(f"||W_hat{j}|| (-)")
        ax_w.ticklabel_format(axis="y", useOffset=False)  # the norms barely move: show their values
        for ax in (ax_g, ax_w):
            ax.grid(alpha=0.3)
    mark_exchanges(axes.flat, {name: run}, {name: colour})
    axes[0][0].set_title("uncertainty: true and estimated")
    axes[0][1].set_title("L2 norm of the weight vector")
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    fig.suptitle(f"{name}: SRWNN outputs and weight norms, q{joints[0]}..q{joints[-1]}")
    fig.tight_layout()
    return fig


def torque_figure(runs, colours):
    """tau1..tau8, and the stance-toe moment tau0 first when a run's toe is actuated."""
    actuated = [name for name, r in runs.items() if actuated_toe(r)]
    joints = ([0] if actuated else []) + actuated_joints(runs)
    rows = (len(joints) + 1) // 2
    fig, axes = plt.subplots(rows, 2, figsize=(11, 2.3 * rows), sharex=True, squeeze=False)
    for k, j in enumerate(joints):
        ax = axes[k // 2][k % 2]
        for name, r in runs.items():
            ax.plot(r["time"], r[f"tau{j}"], lw=1.0, color=colours[name], label=name)
        ax.set_ylabel(f"tau{j} (N m)" if j else "tau0 toe moment (N m)")
        ax.grid(alpha=0.3)
    for ax in axes.flat[len(joints):]:
        ax.set_visible(False)
    for ax in axes.flat[len(joints) - 2:len(joints)]:
        ax.xaxis.set_tick_params(labelbottom=True)
        ax.set_xlabel("time (s)")
    mark_exchanges(axes.flat[:len(joints)], runs, colours)
    axes[0][0].legend(fontsize=8, loc="best")
    if not actuated:
        title = "control torques tau1..tau8 (tau0 = 0: the stance toe is passive)"
    elif len(actuated) == len(runs):
        title = "stance-toe moment tau0 (actuated toe) and control torques tau1..tau8"
    else:
        title = f"control torques tau1..tau8, and tau0 (stance toe actuated in {', '.join(actuated)})"
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def stance_toe_figure(runs, colours):
    fig, ax = plt.subplots(figsize=(8, 3.5))
    plot_reference(ax, runs, "q_d0", colours)
    for name, r in runs.items():
        ax.plot(r["time"], r["q0"], lw=1.0, color=colours[name], label=f"actual ({name})")
    mark_exchanges([ax], runs, colours)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("q0 (rad)")
    ax.set_title(f"stance-toe angle q0 ({toe_kind(runs)}): planned and actual")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    return fig


def contact_figure(runs, colours, mu, min_normal_force):
    """The ground's force on the stance contact (contact_fx_N, contact_fy_N) and the friction ratio
    |F_x|/F_y it needs (where F_y > 0), against the scenario's limits."""
    fig, (ax_f, ax_r) = plt.subplots(2, 1, figsize=(11, 6), sharex=True)
    peak = 0.0
    for name, r in runs.items():
        ax_f.plot(r["time"], r["contact_fy_N"], lw=1.0, color=colours[name], label=f"F_y ({name})")
        ax_f.plot(r["time"], r["contact_fx_N"], lw=0.8, ls="--", color=colours[name], label=f"F_x ({name})")
        fy = r["contact_fy_N"]
        ratio = np.full(fy.shape, np.nan)
        up = fy > 0
        ratio[up] = np.abs(r["contact_fx_N"][up]) / fy[up]
        peak = max(peak, float(np.max(ratio[up]))) if np.any(up) else peak
        ax_r.plot(r["time"], ratio, lw=1.0, color=colours[name], label=name)
    ax_f.axhline(min_normal_force, color="k", lw=0.8, ls=":", label=f"min normal force {min_normal_force:g} N")
    ax_r.axhline(mu, color="k", lw=0.8, ls=":", label=f"friction coefficient mu = {mu:g}")
    ax_f.set_ylabel("ground force on the stance contact (N)")
    ax_r.set_ylabel("|F_x| / F_y (where F_y > 0)")
    if peak > 10 * mu:  # a ratio near F_y = 0 dwarfs the rest
        ax_r.set_yscale("log")
    ax_r.set_xlabel("time (s)")
    for ax in (ax_f, ax_r):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    mark_exchanges([ax_f, ax_r], runs, colours)
    fig.suptitle("stance contact: the ground's force F = sum m_i a_com_i + m g, and the friction it needs")
    fig.tight_layout()
    return fig


def phase_of(run, c):
    """theta = c q and thetadot = c qdot of a run (the gait's phase variable)."""
    theta = sum(cj * run[f"q{j}"] for j, cj in enumerate(c))
    thetadot = sum(cj * run[f"qdot{j}"] for j, cj in enumerate(c))
    return theta, thetadot


def phase_portrait_figure(runs, colours, c, orbit):
    """The zero dynamics' phase plane: every run's (theta, thetadot) over all its steps against the
    designed periodic orbit (one step from theta+ to theta-, the jump at the impact closing it)."""
    fig, ax = plt.subplots(figsize=(8, 5.5))
    for name, r in runs.items():
        theta, thetadot = phase_of(r, c)
        ax.plot(theta, thetadot, lw=0.6, color=colours[name], alpha=0.8, label=name)
    ax.plot(orbit["theta"], orbit["thetadot"], "k--", lw=1.6, label="designed orbit (one step)")
    ax.plot([orbit["theta"][-1], orbit["theta"][0]], [orbit["thetadot"][-1], orbit["thetadot"][0]], "k:", lw=1.0,
            label="impact (the jump to the next step)")
    ax.set_xlabel("phase theta = c q (rad)")
    ax.set_ylabel("thetadot (rad/s)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.suptitle("hybrid zero dynamics: phase portrait of the walk against the periodic orbit")
    fig.tight_layout()
    return fig


def poincare_figure(runs, colours, c, orbit):
    """The Poincare section just after each impact: thetadot+ of step k against the fixed point's,
    and the distance to it (log scale: a straight line of slope log(delta^2) when it converges)."""
    fig, (ax_v, ax_d) = plt.subplots(1, 2, figsize=(11, 4.5))
    fixed = orbit["thetadot"][0]
    for name, r in runs.items():
        _, thetadot = phase_of(r, c)
        steps = r["step"].astype(int)
        firsts = np.r_[0, np.nonzero(np.diff(steps))[0] + 1]  # the first sample of every step
        k = steps[firsts]
        ax_v.plot(k, thetadot[firsts], "o-", ms=3, lw=0.8, color=colours[name], label=name)
        distance = np.abs(thetadot[firsts] - fixed)
        ax_d.semilogy(k, np.maximum(distance, 1e-12), "o-", ms=3, lw=0.8, color=colours[name], label=name)
    ax_v.axhline(fixed, color="k", ls="--", lw=1.0, label=f"fixed point {fixed:.4g} rad/s")
    ax_v.set_xlabel("step k")
    ax_v.set_ylabel("thetadot just after the impact (rad/s)")
    ax_d.set_xlabel("step k")
    ax_d.set_ylabel("|thetadot+ - fixed point| (rad/s)")
    for ax in (ax_v, ax_d):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Poincare iterates: the post-impact phase rate, step by step")
    fig.tight_layout()
    return fig


def toe_kind(runs):
    actuated = [name for name, r in runs.items() if actuated_toe(r)]
    if not actuated:
        return "passive"
    return "actuated" if len(actuated) == len(runs) else f"actuated in {', '.join(actuated)}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, help="directory for the PNG files and figures.json")
    parser.add_argument("--run", action="append", required=True, metavar="NAME=CSV", help="a run's timeseries.csv")
    parser.add_argument("--network", action="append", default=[], metavar="NAME", help="a run whose controller has SRWNNs")
    parser.add_argument("--dpi", type=int, default=110)
    parser.add_argument("--friction-coefficient", type=float, default=0.6, help="the scenario's mu (line in the contact figure)")
    parser.add_argument("--min-normal-force", type=float, default=0.0, help="the scenario's min_normal_force, N")
    parser.add_argument("--phase", help="c of the phase variable theta = c q, comma-separated (a gait for the zero dynamics)")
    parser.add_argument("--orbit", help="CSV of the designed orbit over one step (columns theta, thetadot)")
    a = parser.parse_args()
    if bool(a.phase) != bool(a.orbit):
        parser.error("--phase and --orbit go together")

    runs = {}
    for spec in a.run:
        name, sep, path = spec.partition("=")
        if not sep or not name or not path:
            parser.error(f"--run '{spec}': expected NAME=CSV")
        runs[name] = load(path)
    for name in a.network:
        if name not in runs:
            parser.error(f"--network '{name}': no --run of that name")
    cycle = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    colours = {name: cycle[k % len(cycle)] for k, name in enumerate(runs)}
    names = ", ".join(runs)

    os.makedirs(a.out, exist_ok=True)
    manifest = []

    def save(fig, file, caption):
        fig.savefig(os.path.join(a.out, file), dpi=a.dpi)
        plt.close(fig)
        manifest.append({"file": file, "caption": caption})

    joints = actuated_joints(runs)
    for fig, part in zip((5, 6), halves(joints)):
        file_span, text_span = span(part)
        save(joint_figure(runs, part, colours, f"joint angles and errors {text_span} ({names})"),
             f"fig{fig}_joints_{file_span}.png",
             f"Fig. {fig} equivalent: joint angles {text_span}, actual ({names}) against desired, and their tracking errors")
    for name in a.network:
        for fig, part in zip((7, 8), halves(joints)):
            file_span, text_span = span(part)
            save(network_figure(runs[name], name, part, colours[name]), f"fig{fig}_srwnn_{file_span}_{name}.png",
                 f"Fig. {fig} equivalent ({name}): SRWNN outputs Gamma_hat against the true uncertainty Gamma, and "
                 f"||W_hat||, networks {part[0]}..{part[-1]}")
    save(torque_figure(runs, colours), "fig9_torques.png",
         f"Fig. 9 equivalent: control torques tau1..tau{joints[-1]} ({names})"
         + ("" if toe_kind(runs) == "passive" else f", and the stance-toe moment tau0 ({toe_kind(runs)} toe)"))
    save(stance_toe_figure(runs, colours), "stance_toe.png",
         f"The stance-toe angle q0 ({toe_kind(runs)} toe), planned against actual (the paper shows none)")
    if all("contact_fx_N" in r and "contact_fy_N" in r for r in runs.values()):
        save(contact_figure(runs, colours, a.friction_coefficient, a.min_normal_force), "contact_force.png",
             f"The ground's force on the stance contact ({names}) and the friction ratio |F_x|/F_y it needs, against "
             f"mu = {a.friction_coefficient:g} and the min normal force {a.min_normal_force:g} N (the paper shows none)")

    if a.phase:
        c = [float(x) for x in a.phase.split(",")]
        orbit = load(a.orbit)
        save(phase_portrait_figure(runs, colours, c, orbit), "phase_portrait.png",
             f"The zero dynamics' phase plane: (theta, thetadot) of every step ({names}) against the designed periodic "
             f"orbit (the paper shows none)")
        save(poincare_figure(runs, colours, c, orbit), "poincare_iterates.png",
             f"Poincare iterates: the phase rate just after each impact ({names}) and its distance to the fixed point")

    with open(os.path.join(a.out, "figures.json"), "w") as f:
        json.dump(manifest, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
