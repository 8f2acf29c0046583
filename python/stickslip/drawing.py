"""The drawing primitives of stickslip's figures (matplotlib), from plain numpy arrays.

:mod:`stickslip.plot` draws every figure of the command-line tool with these functions, from the
folders the commands write; a notebook that computes the same data (with the ``stickslip`` Python
bindings or from the CSV files) draws the same picture by calling them directly. ``stickslip.plot``
re-exports them, so ``stickslip.plot.stability_chart`` and ``stickslip.drawing.stability_chart``
are the same function.

* :func:`hurwitz_curves` - Hurwitz determinants against a parameter, one curve per belt speed
  (paper Figs. 2 and 3);
* :func:`stability_chart` - region map, boundary branches and marked points (paper Fig. 4);
* :func:`eigenvalue_parts` - real or imaginary parts of tracked eigenvalues (paper Figs. 8, 9);
* :func:`phase_portrait` - a trajectory in (x - x_e, dx/dt) (paper Figs. 5-7);
* :func:`bifurcation_diagram` - amplitude against a parameter: equilibrium branch (stable solid,
  unstable dashed), brute-force sweeps up and down, and, when given, continued cycle branches;
* :func:`basin_fractions`, :func:`basin_plane` - basin stability: each attractor's fraction
  against the study's parameter with its standard error, and the samples in a plane of two states
  coloured by their attractor;
* :func:`attractor_map` - the attractor of each cell of a two-parameter grid with the linear
  stability boundary over it;
* :func:`read_csv`, :func:`save` - a stickslip CSV as arrays; a figure as PNG and SVG.

Like plot.py, this file imports nothing from the compiled module.
"""
from __future__ import annotations

import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402

STYLE = {
    "figure.figsize": (6.4, 4.4),
    "figure.dpi": 110,
    "savefig.dpi": 200,
    "font.size": 10,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "legend.fontsize": 8,
    "legend.framealpha": 0.9,
}


def read_csv(path):
    """Read a stickslip CSV: returns (header, columns as float arrays). Header cells keep units;
    an empty cell (a value that does not exist, such as basin's param_value without a parameter)
    reads as nan."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    data = np.array([[float(v) if v else np.nan for v in r] for r in rows[1:]], dtype=float)
    if data.size == 0:
        data = np.zeros((0, len(header)))
    return header, [data[:, i] for i in range(len(header))]


def save(fig, stem):
    """Write stem.png and stem.svg."""
    fig.savefig(stem + ".png", bbox_inches="tight")
    fig.savefig(stem + ".svg", bbox_inches="tight")
    plt.close(fig)


def hurwitz_curves(ax, x, curves, colors_by, xlabel, ylabel, title=None, cbar_label=None,
                   symlog=False):
    """One curve per entry of ``curves`` (list of arrays over ``x``), coloured by ``colors_by``."""
    cmap = plt.get_cmap("viridis")
    lo, hi = float(np.min(colors_by)), float(np.max(colors_by))
    for c, y in zip(colors_by, curves):
        t = 0.0 if hi == lo else (c - lo) / (hi - lo)
        ax.plot(x, y, color=cmap(t), lw=1.0)
    ax.axhline(0.0, color="k", lw=0.8)
    if symlog:
        ax.set_yscale("symlog", linthresh=max(1.0, float(np.nanmax(np.abs(curves))) * 1e-3))
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title)
    sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(lo, hi))
    cb = ax.figure.colorbar(sm, ax=ax)
    cb.set_label(cbar_label or "")
    return ax


def stability_chart(ax, x, y, labels, boundaries, points=(), xlabel="", ylabel="",
                    zone_names=("I (stable)", "II (unstable)"), title=None, bautin=()):
    """Region map (labels 0 = stable, > 0 unstable) with boundary branches and named points.

    ``labels`` has shape (len(y), len(x)); ``boundaries`` is a list of (xs, ys) or (xs, ys, l1)
    arrays (with l1, the first Lyapunov coefficient per point, sub- and supercritical parts are
    drawn differently); ``points`` is a list of (name, x, y); ``bautin`` a list of
    (label, x, y, marker) for generalized Hopf points.
    """
    ax.grid(False)
    stable = (np.asarray(labels) == 0).astype(float)
    cmap = ListedColormap(["#f4c7c3", "#cfe8cf"])  # unstable, stable
    ax.pcolormesh(x, y, stable, cmap=cmap, shading="nearest", vmin=0, vmax=1, rasterized=True)
    labelled = set()
    for b in boundaries:
        bx, by = np.asarray(b[0]), np.asarray(b[1])
        l1 = np.asarray(b[2]) if len(b) > 2 else np.full(bx.shape, np.nan)
        if np.all(np.isnan(l1)):
            name = "stability boundary (Delta_2 = 0)"
            ax.plot(bx, by, color="k", lw=1.6, label=None if name in labelled else name)
            labelled.add(name)
            continue
        # Hopf boundary with the first Lyapunov coefficient: supercritical (l1 < 0) solid,
        # subcritical (l1 > 0) dashed; each run joined to the next at their shared point.
        sub = l1 > 0
        for mask, ls, name in ((~sub, "-", "Hopf boundary, supercritical (l1 < 0)"),
                               (sub, "--", "Hopf boundary, subcritical (l1 > 0)")):
            m = mask.copy()
            m[1:] |= mask[:-1]  # include the first point of the next run: no gaps
            ax.plot(np.where(m, bx, np.nan), np.where(m, by, np.nan), ls, color="k", lw=1.6,
                    label=None if name in labelled or not mask.any() else name)
            if mask.any():
                labelled.add(name)
    for name, px, py, marker in bautin:
        ax.plot([px], [py], marker, color="C4", ms=8, label=name)
    for name, px, py in points:
        ax.plot([px], [py], "s", color="C0", ms=5)
        ax.annotate(name, (px, py), textcoords="offset points", xytext=(5, 4), fontsize=9)
    from matplotlib.patches import Patch

    handles, _ = ax.get_legend_handles_labels()
    handles += [Patch(color="#cfe8cf", label="zone " + zone_names[0]),
                Patch(color="#f4c7c3", label="zone " + zone_names[1])]
    ax.legend(handles=handles, loc="upper right")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(False)
    if title:
        ax.set_title(title)
    return ax


def eigenvalue_parts(ax, x, roots, part="real", xlabel="", mark=None, title=None):
    """Real or imaginary parts of tracked eigenvalues; ``roots`` has shape (len(x), n), complex."""
    roots = np.asarray(roots)
    values = roots.real if part == "real" else roots.imag
    for i in range(values.shape[1]):
        ax.plot(x, values[:, i], lw=1.4, label=f"lambda_{i + 1}")
    ax.axhline(0.0, color="k", lw=0.8)
    if mark is not None:
        ax.axvline(mark, color="C3", ls="--", lw=0.9, label=f"Hopf point, sigma2 = {mark:.4f}")
    if part == "real":
        lo = np.nanmin(values)
        ax.set_yscale("symlog", linthresh=1.0)
        ax.set_ylim(lo * 1.2, max(10.0, np.nanmax(values) * 1.2))
    ax.set_xlabel(xlabel)
    ax.set_ylabel(("Re" if part == "real" else "Im") + " lambda [1/s]")
    ax.legend(loc="best")
    if title:
        ax.set_title(title)
    return ax


def phase_portrait(ax, dx, y, t=None, v_belt=None, title=None, tail=None):
    """Trajectory in (x - x_e, dx/dt); the last ``tail`` seconds (if ``t`` is given) drawn bold."""
    dx, y = np.asarray(dx), np.asarray(y)
    ax.plot(dx, y, color="0.55", lw=0.5, label="trajectory")
    if t is not None and tail:
        sel = np.asarray(t) >= np.asarray(t)[-1] - tail
        ax.plot(dx[sel], y[sel], color="C0", lw=1.5, label=f"last {tail:g} s")
    ax.plot([dx[0]], [y[0]], "o", color="C2", ms=5, label="start")
    ax.plot([0.0], [0.0], "+", color="C3", ms=10, mew=1.5, label="equilibrium")
    if v_belt is not None:
        ax.axhline(v_belt, color="C1", ls=":", lw=1.0, label="dx/dt = v_b (v_r = 0, sticking)")
    ax.set_xlabel("x - x_e [m]")
    ax.set_ylabel("dx/dt [m/s]")
    ax.legend(loc="lower left")
    if title:
        ax.set_title(title)
    return ax


def bifurcation_diagram(ax, sweep_up=None, sweep_down=None, hopf=None, param_range=None,
                        branches=(), special_points=(), xlabel="sigma2 [N s/m]", title=None,
                        legend_loc="best", legend_anchor=None):
    """Amplitude of x against a parameter.

    ``sweep_up`` / ``sweep_down``: (values, amplitudes) of brute-force sweeps; ``hopf``: the Hopf
    value, where the equilibrium branch (amplitude 0) changes from unstable (below, dashed) to
    stable (above, solid) - pass ``stable_above=False`` semantics by swapping param_range ends;
    ``branches``: list of (values, amplitudes, stable_mask) of continued cycles (stable solid,
    unstable dashed); ``special_points``: list of (name, value, amplitude).
    """
    if hopf is not None and param_range is not None:
        lo, hi = param_range
        ax.plot([lo, hopf], [0, 0], "k--", lw=1.4, label="equilibrium, unstable")
        ax.plot([hopf, hi], [0, 0], "k-", lw=1.4, label="equilibrium, stable")
        ax.plot([hopf], [0], "s", color="C3", ms=6, label=f"Hopf point ({hopf:.4f})")
    for k, (v, a, stable) in enumerate(branches):
        v, a, stable = np.asarray(v), np.asarray(a), np.asarray(stable, dtype=bool)
        for mask, ls, name in ((stable, "-", "cycles, stable"), (~stable, "--", "cycles, unstable")):
            seg = np.where(mask, a, np.nan)
            ax.plot(v, seg, ls, color="C0", lw=1.4, label=name if k == 0 else None)
    merged = {}  # special points at (nearly) the same place share one marker and label
    for name, v, a in special_points:
        key = (round(v, 4), round(a, 6))
        merged.setdefault(key, (v, a, []))[2].append(name)
    for v, a, names in merged.values():
        ax.plot([v], [a], "D", color="C4", ms=6)
        ax.annotate(" + ".join(sorted(set(names))), (v, a), textcoords="offset points",
                    xytext=(5, 5), fontsize=8)
    if sweep_up is not None:
        ax.plot(sweep_up[0], sweep_up[1], "^", color="C1", ms=4, mfc="none",
                label="simulation, sweep up")
    if sweep_down is not None:
        ax.plot(sweep_down[0], sweep_down[1], "v", color="C2", ms=4, mfc="none",
                label="simulation, sweep down")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("amplitude of x (half peak-to-peak) [m]")
    ax.legend(loc=legend_loc, bbox_to_anchor=legend_anchor)
    if title:
        ax.set_title(title)
    return ax


def annotate_points(ax, points, xytext=(5, 5), fontsize=8):
    """Label points [(x, y, text), ...]; a label that would overlap one already placed (within a
    line's height and 60 points across) moves up a line at a time, so that special points close
    together (a fold and a grazing point, a Bautin point and a cusp) stay readable. Call after the
    data are drawn: the axes' limits and scales decide where the labels fall."""
    ax.get_xlim(), ax.get_ylim()  # settles a pending autoscale: transData is stale until then
    scale = 72.0 / ax.figure.dpi  # display pixels -> points
    line = fontsize * 1.3
    placed = []
    for x, y, text in points:
        px, py = ax.transData.transform((x, y)) * scale
        dy = xytext[1]
        while any(abs(px + xytext[0] - qx) < 60 and abs(py + dy - qy) < line for qx, qy in placed):
            dy += line
        ax.annotate(text, (x, y), textcoords="offset points", xytext=(xytext[0], dy), fontsize=fontsize)
        placed.append((px + xytext[0], py + dy))


def column_named(header, cols, name):
    for h, c in zip(header, cols):
        if h == name or h.split(" [")[0] == name:
            return c
    raise KeyError(name)


def basin_fractions(ax, summary):
    """Each attractor's fraction against the study's parameter, with error bars of one standard
    error (binomial), from a basin summary.json dict; the undecided fraction dotted. A study at
    one point (no parameter) draws the fractions as bars with their standard errors."""
    pts = summary["points"]
    labels = sorted({a["label"] for p in pts for a in p["attractors"]})
    names, fractions, errors = [], [], []
    for lab in labels:
        f, e, kind = [], [], "cycle"
        for p in pts:
            a = [a for a in p["attractors"] if a["label"] == lab]
            f.append(a[0]["fraction"] if a else 0.0)
            e.append(a[0]["standard_error"] if a else 0.0)
            if a:
                kind = a[0]["kind"]
        names.append("equilibrium" if kind == "equilibrium" else "cycle %d" % lab)
        fractions.append(f)
        errors.append(e)
    undecided = [p["undecided"] for p in pts]
    ax.set_ylabel("basin stability (fraction of samples)")
    ax.set_ylim(0 if not summary["param"] else -0.02, 1.02)
    if not summary["param"]:
        # One point: a bar per attractor and one for the undecided samples (the standard error of
        # a fraction f of n samples is sqrt(f (1 - f) / n)).
        n = max(pts[0]["samples"], 1)
        u = undecided[0]
        heights = [f[0] for f in fractions] + [u]
        errs = [e[0] for e in errors] + [np.sqrt(u * (1 - u) / n)]
        colors = ["C%d" % i for i in range(len(names))] + ["0.6"]
        pos = np.arange(len(heights))
        ax.bar(pos, heights, yerr=errs, capsize=4, color=colors, edgecolor="k", linewidth=0.6)
        ax.set_xticks(pos)
        ax.set_xticklabels(names + ["undecided"])
        for x, h, e in zip(pos, heights, errs):
            ax.annotate("%.3f $\\pm$ %.3f" % (h, e), (x, min(h + e, 0.92)), textcoords="offset points",
                        xytext=(0, 4), ha="center", fontsize=8)
        return
    xs = np.array([p["param_value"] for p in pts], dtype=float)
    for name, f, e in zip(names, fractions, errors):
        ax.errorbar(xs, f, yerr=e, marker="o", ms=3, capsize=2, label=name)
    ax.plot(xs, undecided, "k:", label="undecided")
    ax.set_xlabel(summary["param"])
    ax.legend(loc="best")


def basin_plane(ax, header, cols, plane, value=None):
    """The samples (of the study's value closest to `value`, default the first) in the plane of
    two states, coloured by attractor label (undecided grey)."""
    v = cols[0]
    if value is None or not np.all(np.isfinite(v)):
        pick = np.ones(len(v), dtype=bool) if not np.all(np.isfinite(v)) else v == v[0]
    else:
        pick = v == v[np.argmin(np.abs(v - value))]
    a, b = column_named(header, cols, plane[0])[pick], column_named(header, cols, plane[1])[pick]
    lab = column_named(header, cols, "label")[pick]
    for k in sorted(set(lab.tolist())):
        m = lab == k
        name = "undecided" if k < 0 else ("equilibrium" if k == 0 else "cycle %d" % int(k))
        ax.scatter(a[m], b[m], s=6, label=name, color="0.6" if k < 0 else None)
    ax.set_xlabel(plane[0])
    ax.set_ylabel(plane[1])
    ax.legend(loc="best", markerscale=2)


def attractor_map(ax, x, y, kind, amplitude, boundaries=(), xlabel="", ylabel="", logx=False, logy=False,
                  amplitude_label="cycle amplitude"):
    """Cells coloured by the attractor's amplitude (cycles; a log colour scale only when the
    amplitudes span more than a decade), equilibria white and undecided grey, with the chart's
    linear stability boundaries (lists of (x, y) arrays) over it; the legend names each kind of
    cell present."""
    from matplotlib.patches import Patch
    xs, ys = np.unique(x), np.unique(y)
    amp = np.full((len(ys), len(xs)), np.nan)
    kin = np.full((len(ys), len(xs)), np.nan)
    ix, iy = np.searchsorted(xs, x), np.searchsorted(ys, y)
    amp[iy, ix] = np.where(kind == 1, amplitude, np.nan)
    kin[iy, ix] = kind
    ax.pcolormesh(xs, ys, np.where(kin == 2, 1.0, np.nan), cmap=ListedColormap(["0.7"]), shading="nearest")
    handles = []
    if np.any(kin == 0):
        handles.append(Patch(facecolor="white", edgecolor="k", linewidth=0.6, label="equilibrium"))
    if np.any(kin == 2):
        handles.append(Patch(facecolor="0.7", edgecolor="k", linewidth=0.6, label="undecided"))
    pos = amp[np.isfinite(amp) & (amp > 0)]
    if pos.size:
        from matplotlib.colors import LogNorm, Normalize
        lo, hi = pos.min(), pos.max()
        norm = LogNorm(vmin=lo, vmax=hi) if hi > 10 * lo else Normalize(vmin=lo, vmax=hi if hi > lo else lo * 1.01)
        m = ax.pcolormesh(xs, ys, amp, cmap="viridis", shading="nearest", norm=norm)
        plt.colorbar(m, ax=ax, label=amplitude_label)
        handles.append(Patch(facecolor=plt.get_cmap("viridis")(0.6), edgecolor="k", linewidth=0.6,
                             label="cycle (colour: amplitude)"))
    for i, (bx, by) in enumerate(boundaries):
        line, = ax.plot(bx, by, "r-", lw=1.2)
        if i == 0:
            line.set_label("linear stability boundary (chart)")
            handles.append(line)
    if logx:
        ax.set_xscale("log")
    if logy:
        ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if handles:
        ax.legend(handles=handles, loc="best", fontsize=8)