#!/usr/bin/python3
"""The paper's scenario from Python: IABC and CTC on the nine-link biped, and a Fig. 5-style
figure of the joint tracking errors of q1..q4 (docs/python.md).

Notebook-style: every `# %%` starts a cell (VS Code, Spyder, Jupytext run them one by one).
As a script:

    PYTHONPATH=build/python /usr/bin/python3 docs/python_example.py --out fig5.png
    PYTHONPATH=build/python /usr/bin/python3 docs/python_example.py --out fig5.png --duration 0.2

Without --duration the whole scenario runs (0.9 s of the first step, until the touchdown grace
ends it with status no-touchdown: docs/controllers.md; about a second of wall time per controller
with the Simbody plant). ctest runs it with --duration 0.05 (tests/python/CMakeLists.txt).
"""
# %% Imports and options
import argparse
import sys
import threading

import numpy as np

import biped

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--out", required=True, help="figure file (PNG, PDF or SVG, by its extension)")
parser.add_argument("--duration", type=float, help="simulated time in s (default: the scenario's whole run)")
parser.add_argument("--controllers", nargs="+", default=["iabc", "ctc"], help="controllers to compare")
args = parser.parse_args(None if "ipykernel" not in sys.modules else ["--out", "fig5.png"])

# %% The robot and its dynamics at the paper's initial posture
robot = biped.Robot()  # biped/robots/nine_link.toml, Table 1
print(robot, "actuated:", robot.actuated_joints)
gait = biped.Gait("steady")  # the pattern of Fig. 3(b)
q0 = gait.sample(0.0)["q"]
M = robot.nominal(q0)["M"]
M_actual = robot.actual(q0, t=0.0)["M"]
print(f"cond(M) = {np.linalg.cond(M):.3g}, |Mbar - M| / |M| at t = 0: {np.linalg.norm(M_actual - M) / np.linalg.norm(M):.3g}")

# %% Run the paper's scenario once per controller, in threads (the GIL is released during a run)
overrides = {} if args.duration is None else {"duration": args.duration}
runs = {}


def run(controller):
    runs[controller] = biped.simulate(overrides=overrides, controller=controller)


threads = [threading.Thread(target=run, args=(c,)) for c in args.controllers]
for t in threads:
    t.start()
for t in threads:
    t.join()
for name in args.controllers:
    s = runs[name].summary
    print(f"{name}: status {s['status']}, {s['samples']} samples to t = {s['end_time']:.4g} s, "
          f"worst-joint RMS error {max(s['rms_error']):.3g} rad")

# %% Fig. 5-style: tracking errors of q1..q4 against time
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

styles = {"iabc": dict(color="#0072B2", linestyle="-", linewidth=1.4),
          "ctc": dict(color="#009E73", linestyle=(0, (1.0, 1.5)), linewidth=1.4),
          "backstepping": dict(color="#D55E00", linestyle=(0, (4.0, 2.0)), linewidth=1.0)}
fig, axes = plt.subplots(2, 2, figsize=(7.0, 4.6), sharex=True)
for j, ax in zip(range(1, 5), axes.flat):
    for name in args.controllers:
        ts = runs[name].timeseries
        ax.plot(ts["time"], ts[f"error{j}"], label=name, **styles.get(name, {}))
    ax.set_title(f"$e_{j} = q_{j} - q_{{d{j}}}$ ({robot.joint_names[j]})")
    ax.set_ylabel("rad")
    ax.grid(alpha=0.3)
for ax in axes[-1]:
    ax.set_xlabel("time (s)")
axes[0, 0].legend()
fig.suptitle("Joint tracking errors, paper scenario (nine-link biped, Table 1 uncertainty)")
fig.tight_layout()
fig.savefig(args.out, dpi=150)
print("wrote", args.out)
