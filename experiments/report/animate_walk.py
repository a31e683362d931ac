#!/usr/bin/python3
"""An animated walk as GIF (matplotlib's PillowWriter) or MP4 (FFMpegWriter, needs ffmpeg), drawn
from the world positions that `biped animate RUN_DIR --positions FILE.csv` writes (columns:
experiments/report/walk_animation.hpp, walkPositionsCsv; docs/experiments.md, "Watching a walk").
One frame per row. `biped animate RUN_DIR --out walk.gif` runs this script itself.

usage: animate_walk.py --positions CSV --out FILE.gif|FILE.mp4 --parts sssstwwww --hip 4
                       [--fps 25] [--dpi 80] [--width 512] [--title TEXT] [--whole]
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.animation as animation  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from atomic_output import atomic_path  # noqa: E402

BLUE, ORANGE, GREY = "#1f4e79", "#d9822b", "#555555"


def load(path):
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        rows = list(reader)
    if not rows:
        sys.exit(f"animate_walk.py: {path}: no samples")
    stance = [r[header.index("stance")] for r in rows]
    numeric = [i for i, name in enumerate(header) if name != "stance"]
    data = np.array([[float(r[i]) for i in numeric] for r in rows])
    columns = {header[i]: data[:, k] for k, i in enumerate(numeric)}
    return columns, stance


def colour(part, stance):
    if part == "t":
        return GREY
    return BLUE if (part == "s") == (stance == "right") else ORANGE


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--positions", required=True, help="positions CSV of biped animate --positions")
    ap.add_argument("--out", required=True, help="FILE.gif or FILE.mp4")
    ap.add_argument("--parts", required=True, help="one letter per tree link: s stance leg, w swing leg, t torso")
    ap.add_argument("--hip", type=int, required=True, help="the tree link whose proximal joint is the hip")
    ap.add_argument("--fps", type=float, default=25.0, help="frames per second of the file (real time: the rows' rate)")
    ap.add_argument("--dpi", type=int, default=80)
    ap.add_argument("--width", type=int, default=512, help="frame width in pixels (the height follows the view)")
    ap.add_argument("--title", default="")
    ap.add_argument("--whole", action="store_true", help="show the whole walk instead of following the hip")
    a = ap.parse_args()

    ext = os.path.splitext(a.out)[1].lower()
    if ext not in (".gif", ".mp4"):
        sys.exit(f"animate_walk.py: --out {a.out}: unknown extension '{ext}'; valid: .gif, .mp4")
    if ext == ".mp4" and not animation.writers.is_available("ffmpeg"):
        sys.exit("animate_walk.py: writing .mp4 needs ffmpeg (Debian package ffmpeg); write .gif instead")

    cols, stance = load(a.positions)
    n = len(a.parts)
    t = cols["time_s"]
    step = cols["step"]

    def points(prefix, f):
        xs, ys = [], []
        for i in range(n):
            xs.append((cols[f"{prefix}joint{i}_x_m"][f], cols[f"{prefix}end{i}_x_m"][f]))
            ys.append((cols[f"{prefix}joint{i}_y_m"][f], cols[f"{prefix}end{i}_y_m"][f]))
        return xs, ys

    every = [c for name, c in cols.items() if name.endswith("_x_m")]
    every_y = [c for name, c in cols.items() if name.endswith("_y_m")]
    x_min, x_max = min(c.min() for c in every), max(c.max() for c in every)
    y_lo, y_hi = min(0.0, min(c.min() for c in every_y)) - 0.12, max(c.max() for c in every_y) + 0.15
    height = y_hi - y_lo
    width = 1.6 * height
    if a.whole:
        width = max(width, x_max - x_min + 0.3)
    inches = a.width / a.dpi
    fig, ax = plt.subplots(figsize=(inches, inches * (height / width if a.whole else 0.625)))
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.axhline(0.0, color="#333333", lw=1.2)
    ax.plot(cols[f"planned_joint{a.hip}_x_m"], cols[f"planned_joint{a.hip}_y_m"], color="#aaaaaa", lw=1.2)
    ax.plot(cols[f"joint{a.hip}_x_m"], cols[f"joint{a.hip}_y_m"], color="black", lw=0.8)
    widths = {"s": 4.0, "w": 2.0, "t": 5.0}
    actual = [ax.plot([], [], lw=widths[p], solid_capstyle="round", marker="o", ms=3, mfc="white")[0] for p in a.parts]
    # The planned posture over the actual one, thin, dashed and black: it shows where tracking is exact.
    planned = [ax.plot([], [], lw=1.1, ls=(0, (4, 3)), color="#111111", alpha=0.9, zorder=5)[0] for _ in range(n)]
    label = ax.text(0.01, 0.98, "", transform=ax.transAxes, va="top", family="monospace", fontsize=9)
    if a.title:
        ax.set_title(a.title, fontsize=9)
    # The limits of a frame before the layout, so that the axis labels are inside the figure.
    ax.set_xlim(x_min - 0.15, x_min - 0.15 + width)
    ax.set_ylim(y_lo, y_hi)
    fig.tight_layout()

    def draw(f):
        for lines, prefix in ((planned, "planned_"), (actual, "")):
            xs, ys = points(prefix, f)
            for i, line in enumerate(lines):
                line.set_data(xs[i], ys[i])
                if lines is actual:
                    line.set_color(colour(a.parts[i], stance[f]))
        if a.whole:
            ax.set_xlim(x_min - 0.15, x_min - 0.15 + width)
        else:
            hip = cols[f"joint{a.hip}_x_m"][f]
            ax.set_xlim(hip - width / 2, hip + width / 2)
        ax.set_ylim(y_lo, y_hi)
        label.set_text(f"t = {t[f]:.3f} s  step {int(step[f])}  stance {stance[f]}")
        return planned + actual + [label]

    movie = animation.FuncAnimation(fig, draw, frames=len(t), blit=False)
    writer = animation.PillowWriter(fps=a.fps) if ext == ".gif" else animation.FFMpegWriter(fps=a.fps)
    with atomic_path(a.out) as temporary:
        movie.save(temporary, writer=writer, dpi=a.dpi)
    print(f"animate_walk.py: wrote {a.out} ({len(t)} frames)")


if __name__ == "__main__":
    main()
