"""The one look of every figure `biped reproduce` and `biped sweep plot` draw (matplotlib):
fonts and sizes, one colour and line style per controller, the reference's style, the output
formats (PNG at 300 dpi beside PDF and SVG), one legend per figure, and the clipping of impact
spikes. Imported by plot_reproduction.py and sweep_plot.py; docs/experiments.md ("Figures")
describes the result.

Controller styles: the known controllers have fixed entries in CONTROLLERS (Okabe-Ito colours,
safe for colour-blind readers and in grey scale thanks to the line styles). Any other name (a
plugin) gets a fallback from FALLBACK_COLOURS x FALLBACK_DASHES chosen by a hash of its name, so
it looks the same in every figure and every run; styles_for() resolves collisions within one
figure. Curves that lie on top of each other (IABC and its ablation) stay distinguishable: the
solid line is drawn first and widest, the dashed and dotted ones over it in other colours, so
the gaps of the dashes show the curve below.
"""
import os
import zlib

import numpy as np

from atomic_output import atomic_path


def _pyplot():
    """matplotlib.pyplot with the Agg backend (files only, no display), imported when first
    drawn: the style table and the checks of the options stay fast (sweep_plot.py's errors)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt

DPI = 300
FORMATS = ("png", "pdf", "svg")

RC = {
    "font.family": "serif",
    "font.serif": ["STIXGeneral", "DejaVu Serif"],
    "mathtext.fontset": "stix",
    "font.size": 9,
    "axes.titlesize": 9,
    "axes.labelsize": 9,
    "legend.fontsize": 8,
    "xtick.labelsize": 8,
    "ytick.labelsize": 8,
    "figure.titlesize": 10,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "grid.linewidth": 0.5,
    "axes.linewidth": 0.6,
    "lines.solid_capstyle": "butt",
    "pdf.fonttype": 42,  # TrueType in the PDF: text stays text, editable and searchable
    "svg.fonttype": "path",  # SVG text as paths: the same look without the fonts installed
    "savefig.bbox": "tight",
    "savefig.pad_inches": 0.03,
}

# name -> matplotlib line properties. zorder: the solid line lowest, dashed and dotted above it.
CONTROLLERS = {
    "iabc": {"color": "#0072B2", "linestyle": "-", "linewidth": 1.6, "zorder": 3, "marker": "o"},
    "backstepping": {"color": "#D55E00", "linestyle": (0, (4.0, 2.0)), "linewidth": 1.1, "zorder": 4, "marker": "s"},
    "ctc": {"color": "#009E73", "linestyle": (0, (1.0, 1.5)), "linewidth": 1.6, "zorder": 5, "marker": "^"},
    "ctc_matched": {"color": "#CC79A7", "linestyle": (0, (6.0, 1.5, 1.0, 1.5)), "linewidth": 1.2, "zorder": 5,
                    "marker": "D"},
}
# Plugins and other names: colours and dashes none of the known controllers use.
FALLBACK_COLOURS = ("#E69F00", "#56B4E9", "#882255", "#661100", "#332288", "#999933", "#AA4499", "#5D3A9B")
FALLBACK_DASHES = ((0, (3.0, 1.0, 1.0, 1.0, 1.0, 1.0)), (0, (8.0, 2.0)), "-", (0, (2.0, 2.0)))
FALLBACK_MARKERS = ("v", "P", "X", "*", "h", "<", ">", "p")

# The planned (desired, reference) signal: a wide pale band under every controller's curve, so
# it shows even where a controller tracks it exactly.
REFERENCE = {"color": "#9a9a9a", "linestyle": "-", "linewidth": 3.2, "alpha": 0.55, "zorder": 1}
# A true signal a controller estimates (Gamma against Gamma_hat): thin black.
TRUTH = {"color": "black", "linestyle": "-", "linewidth": 0.9, "zorder": 2}
# Limits (friction coefficient, min normal force, a fixed point): thin black dash-dot.
LIMIT = {"color": "black", "linestyle": (0, (5.0, 2.0, 1.0, 2.0)), "linewidth": 0.8, "zorder": 2}


def apply():
    """Sets the rcParams of every figure (call once, before drawing)."""
    _pyplot().rcParams.update(RC)


def _fallback(name, k=0):
    h = zlib.crc32(name.encode()) + k
    return {"color": FALLBACK_COLOURS[h % len(FALLBACK_COLOURS)],
            "linestyle": FALLBACK_DASHES[(h // len(FALLBACK_COLOURS)) % len(FALLBACK_DASHES)],
            "linewidth": 1.3, "zorder": 5, "marker": FALLBACK_MARKERS[h % len(FALLBACK_MARKERS)]}


def _key(style):
    return style["color"], str(style["linestyle"])


def controller_style(name):
    """The line properties of one controller (a copy): the table's, else the stable fallback."""
    return dict(CONTROLLERS.get(name) or _fallback(name))


def styles_for(names):
    """name -> line properties for the curves of one figure (or one run's figures): the table's
    for known controllers, the hashed fallback for others, the next fallback when two names would
    share a colour and a line style."""
    out, used = {}, set()
    for name in names:
        if name in CONTROLLERS:
            out[name] = dict(CONTROLLERS[name])
            used.add(_key(out[name]))
    for name in names:
        if name in out:
            continue
        k = 0
        style = _fallback(name)
        while _key(style) in used and k < len(FALLBACK_COLOURS) * len(FALLBACK_DASHES):
            k += 1
            style = _fallback(name, k)
        out[name] = style
        used.add(_key(style))
    return out


def line_kwargs(style, **overrides):
    """The keywords of ax.plot for a style (without the marker, which only the sweep plot uses)."""
    kw = {k: v for k, v in style.items() if k != "marker"}
    kw.update(overrides)
    return kw


def save(fig, out_dir, stem, dpi=DPI, formats=FORMATS):
    """Writes stem.png (at dpi), stem.pdf and stem.svg into out_dir, each atomically; returns {format: file name}."""
    files = {}
    for fmt in formats:
        name = f"{stem}.{fmt}"
        with atomic_path(os.path.join(out_dir, name)) as temporary:
            fig.savefig(temporary, dpi=dpi if fmt == "png" else None, format=fmt,
                        metadata=None if fmt != "png" else {"Software": "biped (matplotlib)"})
        files[fmt] = name
    _pyplot().close(fig)
    return files


def figure_legend(fig, axes, ncol=None, extra=()):
    """One legend for the whole figure, under its panels: every distinct label of its axes (first
    occurrence), then `extra` (handle, label) pairs. Labels starting with '_' are skipped."""
    handles, labels = [], []
    for ax in axes:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in labels and not lab.startswith("_"):
                handles.append(h)
                labels.append(lab)
    for h, lab in extra:
        if lab not in labels:
            handles.append(h)
            labels.append(lab)
    if not handles:
        return None
    n = ncol or (len(labels) if len(labels) <= 4 else (len(labels) + 1) // 2)
    return fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=n, frameon=False,
                      handlelength=3.2)


def robust_limits(values, lower=2.0, upper=98.0, margin=0.3, factor=1.0):
    """y limits that leave out impact spikes: the [lower, upper] percentiles of the finite values,
    widened by `margin` of their range on each side. None when nothing would be cut off by more
    than `factor` of that range (the signal has no spikes worth clipping)."""
    v = np.concatenate([np.asarray(x, dtype=float).ravel() for x in values]) if values else np.array([])
    v = v[np.isfinite(v)]
    if v.size < 20:
        return None
    lo, hi = np.percentile(v, [lower, upper])
    span = hi - lo
    if span <= 0:
        span = max(abs(hi), 1e-12)
    bottom, top = lo - margin * span, hi + margin * span
    if v.min() >= bottom - factor * span and v.max() <= top + factor * span:
        return None
    return bottom, top


def clip_spikes(ax, curves, unit, fmt="{:.3g}"):
    """Clips the y axis of a spiky panel to robust_limits and says so: for each side cut off, a
    triangle at the edge at the time of each curve's extreme value (in the curve's colour) and a
    note above the panel with the largest one, its time and curve, e.g. 'clipped: \u25b2 4.65e+04 N m at
    t = 2.42 s (iabc)', both sides on one line. `curves` is a list of (label, time, values, colour). Returns True when it clipped."""
    limits = robust_limits([c[2] for c in curves])
    if limits is None:
        return False
    bottom, top = limits
    ax.set_ylim(bottom, top)
    notes = []
    for symbol, beyond, edge, marker, pick in (("\u25b2", lambda v: v > top, top, "^", np.nanargmax),
                                              ("\u25bc", lambda v: v < bottom, bottom, "v", np.nanargmin)):
        worst = None
        for label, t, v, colour in curves:
            v = np.asarray(v, dtype=float)
            t = np.asarray(t, dtype=float)
            mask = beyond(v)
            if not np.any(mask):
                continue
            k = pick(np.where(mask, v, np.nan))
            ax.plot([t[k]], [edge], marker=marker, color=colour, ms=4.5, clip_on=False, zorder=6, ls="none",
                    markeredgecolor="black", markeredgewidth=0.4, label="_clipped")
            if worst is None or abs(v[k]) > abs(worst[1]):
                worst = (t[k], v[k], label)
        if worst is not None:
            notes.append(f"{symbol} {fmt.format(worst[1])} {unit} at $t$ = {worst[0]:.3g} s ({worst[2]})")
    # Above the panel's frame, right-aligned (panel titles are left-aligned): a note never covers a curve.
    ax.text(1.0, 1.01, "clipped: " + ";  ".join(notes), transform=ax.transAxes, fontsize=6.5, va="bottom", ha="right",
            clip_on=False, zorder=7)
    return True
