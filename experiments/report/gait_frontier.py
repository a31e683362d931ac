#!/usr/bin/env python3
"""The frontier of a robot's gaits: the least peak joint torque a periodic walking gait needs, over
a grid of step lengths and speeds (docs/gaits.md, "The frontier").

Every grid point is one `biped gait optimize --method collocation --objective peak-torque` from
straight steps, on the design request of --config with the step length and speed of the point and,
by default, without the robot file's torque limits (the question is what torque the gait needs;
--keep-torque-limits asks instead which points are walkable within them). Every other limit of the
request holds: joint ranges, joint speeds, the friction cone, the normal force, the lift-off.

Written into --out:
  designs/L<step>_v<speed>.design.toml   the request of each point
  gaits/L<step>_v<speed>.toml            the gait file IPOPT's answer was written to (also when no
                                         feasible gait was found: its [solver] says what was violated)
  frontier.jsonl                         one line per finished point (a killed run resumes from it)
  frontier.csv                           the table, sorted by step length and speed
  frontier.png/.pdf/.svg                 least peak torque against step length, one line per speed,
                                         the robot file's torque limits as horizontal lines; a
                                         point feasible at its nodes but beyond 1 % on the
                                         verification grid is hollow, x marks no gait found

Usage:
  gait_frontier.py --biped build/bin/biped --robot nine_link \\
      --config gaits/periodic/nine_link.design.toml --out out/frontier-nine-link \\
      [--step-lengths 0.1,0.2,0.3,0.4,0.5] [--speeds 0.2,0.4,0.6,0.8,1.0] [--jobs 2] [--max-iterations 150]
      [--max-refinements 1]
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys
import tomllib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figure_style as fs  # noqa: E402
from atomic_output import write_text  # noqa: E402


VERIFIED_EXCESS = 0.01  # the collocation's refinement threshold (gaits/gait_design_limits.hpp)


def is_verified(row):
    """Feasible at its points and within 1 % on the verification grid (docs/gaits.md)."""
    excess = row.get("max_between_grid_excess")
    return bool(row.get("feasible")) and excess is not None and excess <= VERIFIED_EXCESS


def fail(message):
    print(f"gait_frontier.py: error: {message}", file=sys.stderr)
    sys.exit(2)


def number_list(text, option, low, high):
    try:
        values = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        fail(f"{option} '{text}' is not a comma-separated list of numbers")
    if not values or any(not (low <= v <= high) for v in values):
        fail(f"{option} '{text}': every value must lie in [{low}, {high}]")
    return values


def toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return json.dumps(v)
    return repr(v)


def point_name(step, speed):
    return f"L{step:g}_v{speed:g}"


def design_text(base, step, speed, args):
    """The [design] of --config with this point's step length and speed, the peak-torque objective,
    the iteration cap and (unless kept) no robot torque limits; its [ground] as given."""
    design = dict(base.get("design", {}))
    design.update(step_length=step, speed=speed, objective="peak-torque", max_evaluations=args.max_iterations,
                  max_mesh_refinements=args.max_refinements)
    if not args.keep_torque_limits:
        design["robot_torque_limits"] = False
        design["torque_limit_margin"] = 0.0  # no limit for it to keep a margin from
    lines = [f"# a point of the frontier (gait_frontier.py) from {args.config}", "[design]"]
    lines += [f"{k} = {toml_value(v)}" for k, v in design.items()]
    if "ground" in base:
        lines += ["", "[ground]"] + [f"{k} = {toml_value(v)}" for k, v in base["ground"].items()]
    return "\n".join(lines) + "\n"


def run_point(step, speed, base, args):
    name = point_name(step, speed)
    design_path = os.path.join(args.out, "designs", name + ".design.toml")
    gait_path = os.path.join(args.out, "gaits", name + ".toml")
    write_text(design_path, design_text(base, step, speed, args))
    command = [args.biped, "gait", "optimize", "--robot", args.robot, "--config", design_path,
               "--method", "collocation", "--out", gait_path, "--quiet"]
    done = subprocess.run(command, capture_output=True, text=True)
    row = {"step_length": step, "speed": speed, "feasible": done.returncode == 0, "verified": False,
           "gait_file": gait_path}
    if not os.path.exists(gait_path):
        row.update(error=(done.stderr or done.stdout).strip()[-400:])
        return row
    with open(gait_path, "rb") as f:
        gait = tomllib.load(f)
    orbit, solver = gait.get("orbit", {}), gait.get("solver", {})
    peaks = orbit.get("peak_torque", [])
    worst = max(range(len(peaks)), key=lambda j: peaks[j]) if peaks else None
    joints = list(gait.get("constraints", {}).get("alpha", {}).keys())
    row.update(peak_torque=max(peaks) if peaks else None,
               peak_joint=joints[worst - 1] if worst else None,
               peak_torques=peaks,
               cost_of_transport=orbit.get("cost_of_transport"),
               cost=orbit.get("cost"),
               multiplier=orbit.get("multiplier"),
               peak_friction_ratio=orbit.get("peak_friction_ratio"),
               max_between_grid_excess=orbit.get("max_between_grid_excess"),
               iterations=solver.get("evaluations"),
               time_s=solver.get("time"),
               status=solver.get("status"),
               binding=solver.get("active_constraints", ""))
    row["verified"] = is_verified(row)
    if done.returncode != 0:
        row["error"] = (done.stderr or done.stdout).strip()[-400:]
    return row


def write_table(rows, path):
    columns = ["step_length", "speed", "feasible", "verified", "peak_torque", "peak_joint", "cost_of_transport", "cost",
               "multiplier", "peak_friction_ratio", "max_between_grid_excess", "iterations", "time_s", "status",
               "binding"]
    lines = [",".join(columns)]
    for r in sorted(rows, key=lambda r: (r["step_length"], r["speed"])):
        lines.append(",".join(json.dumps(r.get(c, "")) if isinstance(r.get(c), str) else
                              ("" if r.get(c) is None else str(r.get(c))) for c in columns))
    write_text(path, "\n".join(lines) + "\n")


def torque_limits(robot_toml):
    """The robot file's distinct torque limits, N m, with the joints that have each."""
    try:
        with open(robot_toml, "rb") as f:
            robot = tomllib.load(f)
    except (OSError, tomllib.TOMLDecodeError):
        return {}
    limits = {}
    for joint in robot.get("joints", []):
        if "torque_limit" in joint:
            limits.setdefault(float(joint["torque_limit"]), []).append(joint.get("name", "?"))
    return limits


def plot(rows, speeds, args, limits):
    plt = fs._pyplot()
    fs.apply()
    fig, ax = plt.subplots(figsize=(4.6, 3.2))
    markers = "osD^v<>p"
    for k, v in enumerate(speeds):
        line = sorted((r for r in rows if r["speed"] == v), key=lambda r: r["step_length"])
        # A point without a gait breaks its line (NaN) rather than being bridged.
        xs = [r["step_length"] for r in line]
        ys = [r["peak_torque"] if r["feasible"] else float("nan") for r in line]
        marker = markers[k % len(markers)]
        style = ax.plot(xs, ys, marker=marker, markersize=3.5, linewidth=1.2, label=f"{v:.1f} m/s")[0]
        # Feasible at the points but beyond 1 % between them (not refined far enough): hollow.
        loose = [r for r in line if r["feasible"] and not r["verified"]]
        if loose:
            ax.plot([r["step_length"] for r in loose], [r["peak_torque"] for r in loose], linestyle="none",
                    marker=marker, markersize=5, markerfacecolor="white", color=style.get_color(), zorder=6)
        # No gait: an x on the axis, each speed a little apart so that coinciding ones stay visible.
        shift = (k - (len(speeds) - 1) / 2) * 0.004 * (max(r["step_length"] for r in rows) or 1.0)
        missing = [r["step_length"] + shift for r in line if not r["feasible"]]
        if missing:
            ax.plot(missing, [0] * len(missing), linestyle="none", marker="x", color=style.get_color(),
                    markersize=5, clip_on=False)
    for limit, names in sorted(limits.items()):
        ax.axhline(limit, color="0.35", linewidth=0.8, linestyle=(0, (4, 2)))
        ax.annotate(f"limit {limit:g} N m", xy=(1.0, limit), xycoords=("axes fraction", "data"),
                    xytext=(-2, 2), textcoords="offset points", ha="right", va="bottom", fontsize=7, color="0.25")
    ax.set_xlabel("step length (m)")
    ax.set_ylabel("least peak joint torque (N m)")
    ax.set_ylim(bottom=0)
    ax.set_title(f"{args.robot}: the torque a gait needs" + ("" if not args.keep_torque_limits else
                                                             " (within the robot's limits)"))
    ax.legend(title="speed", loc="upper left", frameon=False)
    ax.text(0.99, 0.01, "x: no gait found; hollow: beyond 1 % between the points", transform=ax.transAxes,
            ha="right", va="bottom", fontsize=7)
    return fs.save(fig, args.out, "frontier")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--biped", required=True, help="the biped executable")
    p.add_argument("--robot", required=True, help="robot file or shipped robot name")
    p.add_argument("--robot-file", help="the robot's TOML file, for the torque-limit lines of the figure")
    p.add_argument("--config", required=True, help="design configuration (a [design] table)")
    p.add_argument("--out", required=True, help="output folder (a killed run resumes in it)")
    p.add_argument("--step-lengths", default="0.1,0.2,0.3,0.4,0.5", help="m, comma-separated")
    p.add_argument("--speeds", default="0.2,0.4,0.6,0.8,1.0", help="m/s, comma-separated")
    p.add_argument("--jobs", type=int, default=max(1, os.cpu_count() or 1), help="designs run at once")
    p.add_argument("--max-iterations", type=int, default=150, help="IPOPT iterations per start and mesh")
    p.add_argument("--max-refinements", type=int, default=1, help="mesh doublings per start (0..4)")
    p.add_argument("--keep-torque-limits", action="store_true",
                   help="design within the robot file's torque limits (which points are walkable)")
    p.add_argument("--no-figure", action="store_true", help="the table only")
    args = p.parse_args(argv)
    steps = number_list(args.step_lengths, "--step-lengths", 1e-3, 5.0)
    speeds = number_list(args.speeds, "--speeds", 1e-3, 10.0)
    if args.jobs < 1:
        fail(f"--jobs {args.jobs}: must be at least 1")
    if not (1 <= args.max_iterations <= 100000):
        fail(f"--max-iterations {args.max_iterations}: valid 1..100000")
    if not (0 <= args.max_refinements <= 4):
        fail(f"--max-refinements {args.max_refinements}: valid 0..4")
    try:
        with open(args.config, "rb") as f:
            base = tomllib.load(f)
    except OSError as e:
        fail(f"--config {args.config}: {e.strerror}")
    except tomllib.TOMLDecodeError as e:
        fail(f"--config {args.config}: not valid TOML: {e}")
    if "design" not in base:
        fail(f"--config {args.config}: no [design] table")
    for sub in ("designs", "gaits"):
        os.makedirs(os.path.join(args.out, sub), exist_ok=True)
    journal = os.path.join(args.out, "frontier.jsonl")
    rows = []
    if os.path.exists(journal):
        with open(journal) as f:
            rows = [json.loads(line) for line in f if line.strip()]
    done = {(r["step_length"], r["speed"]) for r in rows}
    todo = [(L, v) for L in steps for v in speeds if (L, v) not in done]
    total = len(steps) * len(speeds)
    print(f"gait_frontier.py: {total} points, {total - len(todo)} done before, {len(todo)} to design "
          f"with {args.jobs} job(s)", file=sys.stderr)
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool, open(journal, "a") as out:
        futures = [pool.submit(run_point, L, v, base, args) for L, v in todo]
        for k, future in enumerate(concurrent.futures.as_completed(futures), 1):
            row = future.result()
            rows.append(row)
            out.write(json.dumps(row) + "\n")
            out.flush()
            peak = f"{row['peak_torque']:.1f} N m" if row.get("feasible") else "no gait"
            bar = "#" * (20 * (total - len(todo) + k) // total)
            print(f"\r[{bar:<20}] {total - len(todo) + k}/{total}  L {row['step_length']:g} m, "
                  f"v {row['speed']:g} m/s: {peak}        ", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    rows = [r for r in rows if r["step_length"] in steps and r["speed"] in speeds]
    for r in rows:
        r["verified"] = is_verified(r)
    write_table(rows, os.path.join(args.out, "frontier.csv"))
    if not args.no_figure:
        limits = torque_limits(args.robot_file) if args.robot_file else {}
        plot(rows, speeds, args, limits)
    feasible = [r for r in rows if r["feasible"]]
    verified = [r for r in rows if r.get("verified")]
    print(f"gait_frontier.py: {len(feasible)} of {len(rows)} points have a gait ({len(verified)} verified); wrote "
          f"{os.path.join(args.out, 'frontier.csv')}", file=sys.stderr)


if __name__ == "__main__":
    main()
