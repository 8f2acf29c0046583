"""Figures of stickslip (matplotlib), drawn from the folders that the commands write.

Every figure of the command-line tool is drawn here from the CSV and JSON files of its folder, with
the primitives of :mod:`stickslip.drawing` (re-exported here: ``stickslip.plot.stability_chart``
is ``stickslip.drawing.stability_chart``), so a notebook that computes the same data draws the same
picture with the same code:

* :func:`reproduce` - the paper's figures from the folder written by ``stickslip reproduce``
  (Figs. 2-5, 7-10 and the bifurcation diagram, with the fold and grazing curves of cycles);
* :func:`basin` - basin stability (``stickslip basin``): the fractions and the basins in a plane;
* :func:`map_folder` - the attractor map (``stickslip map``);
* :func:`cycles_folder`, :func:`cycle_curve_folder`, :func:`chart_folder` - a cycle branch, a curve
  of cycles' special points, a stability chart (``stickslip cycles``, ``cycle-curve``, ``chart``).

Run as a script: ``/usr/bin/python3 plot.py reproduce|basin|map|cycles|cycle_curve|chart DIR``. This
file and drawing.py import nothing from the compiled module, so they work with matplotlib and numpy
alone.
"""
from __future__ import annotations

import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# The drawing primitives, re-exported: from the package, or from the sibling file when plot.py runs
# as a script (its folder is then sys.path[0]).
try:
    from .drawing import (STYLE, annotate_points, attractor_map, basin_fractions, basin_plane,  # noqa: F401
                          bifurcation_diagram, column_named, eigenvalue_parts, hurwitz_curves,
                          phase_portrait, read_csv, save, stability_chart)
except ImportError:
    from drawing import (STYLE, annotate_points, attractor_map, basin_fractions, basin_plane,  # noqa: F401
                         bifurcation_diagram, column_named, eigenvalue_parts, hurwitz_curves,
                         phase_portrait, read_csv, save, stability_chart)


def _study(summary):
    """The study's points from its summary.json: v_b of Sec. 4.2, S1-S3 by name, the Hopf point."""
    vb = summary.get("study", {}).get("vb_sec_4_2", 1.75e-3)
    points = [(p["point"], p["sigma2"]) for p in summary.get("phase_portraits", [])]
    s2 = dict(points).get("S2", 86.76)
    hopf = [h["value"] for h in summary.get("hopf", {}).get("hopf_points", [])]
    mark = min(hopf, key=lambda v: abs(v - s2)) if hopf else None
    return vb, points, mark


def reproduce_fig2_fig3(folder, summary):
    """Figs. 2, 3: Delta_1 and Delta_2 against sigma2, one curve per belt speed."""
    for stem, ylabel, title in (
        ("fig2_delta1", "Delta_1 = l2 [1/s]", "Fig. 2: Delta_1 against sigma2"),
        ("fig3_delta2", "Delta_2 = l1 l2 - l0 [1/s^3]", "Fig. 3: Delta_2 against sigma2"),
    ):
        header, cols = read_csv(os.path.join(folder, stem + ".csv"))
        speeds = [float(h.split("vb=")[1].split(" ")[0]) for h in header[1:]]
        fig, ax = plt.subplots()
        hurwitz_curves(ax, cols[0], cols[1:], speeds, "sigma2 [N s/m]", ylabel, title,
                       cbar_label="belt speed v_b [m/s]", symlog=stem == "fig3_delta2")
        save(fig, os.path.join(folder, stem))


def read_chart(region_csv, boundary_csv):
    """A chart's region map and its Hopf branches from its CSV files: the axes, the labels (shape
    (len(y), len(x))), and per Hopf branch (xs, ys) or (xs, ys, l1) for stability_chart."""
    header, cols = read_csv(region_csv)
    xs, ys = np.unique(cols[0]), np.unique(cols[1])
    labels = cols[2].reshape(len(ys), len(xs))
    bh, bcols = read_csv(boundary_csv)
    names = [h.split(" [")[0] for h in bh]
    kind = bcols[names.index("kind")] if "kind" in names else np.zeros_like(bcols[0])
    l1col = bcols[names.index("first_lyapunov")] if "first_lyapunov" in names else None
    branches = []
    for b in np.unique(bcols[0]):
        sel = (bcols[0] == b) & (kind == 0)  # Hopf branches only: the stability boundary
        if np.any(sel):
            branches.append((bcols[-2][sel], bcols[-1][sel]) if l1col is None
                            else (bcols[-2][sel], bcols[-1][sel], l1col[sel]))
    return header, xs, ys, labels, branches


def reproduce_fig4(folder, summary):
    """Fig. 4: the stability chart with its Hopf boundary, S1-S3 and the Bautin point."""
    vb, points, _ = _study(summary)
    _, xs, ys, labels, branches = read_chart(os.path.join(folder, "fig4_region_map.csv"),
                                             os.path.join(folder, "fig4_boundary.csv"))
    bautin = [(f"Bautin point ({sp['x']:.4f}, {sp['y']:.4e})", sp["x"], sp["y"], "*")
              for sp in summary.get("chart", {}).get("special_points", []) if sp.get("type") == "bautin"]
    fig, ax = plt.subplots()
    stability_chart(ax, xs, ys, labels, branches,
                    points=[(name, s2, vb) for name, s2 in points],
                    xlabel="viscous damping sigma2 [N s/m]", ylabel="belt speed v_b [m/s]",
                    title="Fig. 4: stability chart", bautin=bautin)
    save(fig, os.path.join(folder, "fig4_chart"))


def reproduce_fig8_fig9(folder, summary):
    """Figs. 8, 9: real and imaginary parts of the eigenvalues against sigma2."""
    vb, _, mark = _study(summary)
    header, cols = read_csv(os.path.join(folder, "fig8_9_eigenvalues.csv"))
    roots = np.stack([cols[1 + 2 * i] + 1j * cols[2 + 2 * i] for i in range((len(cols) - 1) // 2)],
                     axis=1)
    for stem, part, title in (("fig8_real", "real", f"Fig. 8: real parts, v_b = {vb:g} m/s"),
                              ("fig9_imag", "imag", f"Fig. 9: imaginary parts, v_b = {vb:g} m/s")):
        fig, ax = plt.subplots()
        eigenvalue_parts(ax, cols[0], roots, part, "sigma2 [N s/m]", mark=mark, title=title)
        save(fig, os.path.join(folder, stem))


def reproduce_fig5_fig7(folder, summary):
    """Figs. 5-7: the phase portraits at S1, S2, S3."""
    vb, points, _ = _study(summary)
    for k, (name, s2) in enumerate(points):
        stem = f"fig{5 + k}_phase_{name}"
        path = os.path.join(folder, stem + ".csv")
        if not os.path.exists(path):
            continue
        header, cols = read_csv(path)
        fig, ax = plt.subplots()
        phase_portrait(ax, cols[1], cols[2], t=cols[0], v_belt=vb, tail=10.0,
                       title=f"Fig. {5 + k}: {name}, sigma2 = {s2:g}, v_b = {vb:g} m/s")
        save(fig, os.path.join(folder, stem))


def reproduce_bifurcation_diagram(folder, summary):
    """The brute-force sweeps up and down with the cycle branch, its fold and grazing."""
    vb, _, mark = _study(summary)
    sweeps = summary.get("sweeps", [])
    if not sweeps or not os.path.exists(os.path.join(folder, sweeps[0]["file"])):
        return
    fig, axes = plt.subplots(1, len(sweeps), figsize=(11, 4.4))
    for k, (ax, sw) in enumerate(zip(np.atleast_1d(axes), sweeps)):
        rng = (sw["from"], sw["to"])
        header, c = read_csv(os.path.join(folder, sw["file"]))
        up = c[1] == 1
        ok = (c[4] == 0) & (c[3] != 2)  # drop failed and undecided points
        branches, specials = [], []
        cyc = os.path.join(folder, "cycle_branch.csv")
        if os.path.exists(cyc):
            h, b = read_csv(cyc)
            names = [x.split(" [")[0] for x in h]
            stab = b[names.index("stable")] > 0.5
            branches.append((b[names.index("sigma2")], b[names.index("amplitude")], stab))
            for sp in summary.get("cycles", {}).get("special_points", []):
                specials.append((sp["type"], sp["value"], sp["amplitude"]))
        near = k > 0  # the first sweep spans the whole range, the next ones zoom in
        bifurcation_diagram(ax, (c[0][up & ok], c[2][up & ok]), (c[0][~up & ok], c[2][~up & ok]),
                            hopf=mark, param_range=rng, branches=branches,
                            special_points=specials,
                            title="near the Hopf point" if near else f"sigma2 in [{rng[0]:g}, {rng[1]:g}]",
                            # the full range has room under the stick-slip branch
                            legend_loc="lower left",
                            legend_anchor=None if near else (0.02, 0.08))
        ax.set_xlim(*rng)
    fig.suptitle(f"Bifurcation diagram: amplitude of x against sigma2, v_b = {vb:g} m/s")
    fig.tight_layout()
    save(fig, os.path.join(folder, "bifurcation_diagram"))


def cycle_curves_overlay(ax, folder, curves, hopf_x, hopf_y):
    """The fold and grazing curves of cycles of a folder (fold_curve.csv, grazing_curve.csv; their
    summaries ``curves``), their Bautin point and cusp, and the bistable region between the Hopf
    curve (hopf_x, hopf_y) and the fold curve shaded (above the Bautin point: from the Hopf curve
    to the canard's fold). Returns the fold curve's (x, y) or None."""
    fold = None
    for name, colour, ls in (("fold", "C3", "-"), ("grazing", "C2", ":")):
        path = os.path.join(folder, name + "_curve.csv")
        if not os.path.exists(path):
            continue
        _, c = read_csv(path)
        if len(c[0]) == 0:
            continue
        ax.plot(c[0], c[1], ls, color=colour, lw=1.5, label=name + " of cycles")
        if name == "fold":
            fold = (c[0], c[1])
        specials = (curves.get(name) or {}).get("special_points", [])
        for sp in specials:
            ax.plot([sp["x"]], [sp["y"]], "o" if sp["type"] == "bautin" else "v", color="k", ms=6)
        annotate_points(ax, [(sp["x"], sp["y"], sp["type"]) for sp in specials], xytext=(6, -10))
    if fold is not None and len(hopf_x):
        fx, fy = fold
        order = np.argsort(hopf_y)
        hx, hy = np.asarray(hopf_x)[order], np.asarray(hopf_y)[order]
        lo = max(fy.min(), hy.min())
        bautin = [sp["y"] for sp in (curves.get("fold") or {}).get("special_points", []) if sp["type"] == "bautin"]
        if bautin:
            lo = max(lo, bautin[0])
        ys = np.linspace(lo, min(fy.max(), hy.max()), 300)
        top = np.argsort(fy)
        h_at = np.interp(ys, hy, hx)
        f_at = np.interp(ys, fy[top], fx[top])
        ax.fill_betweenx(ys, h_at, np.maximum(f_at, h_at), color="C3", alpha=0.35, lw=0,
                         label="stable equilibrium beside a stable stick-slip cycle")
    return fold


def reproduce_fig10_bistability(folder, summary):
    """Where stick-slip can start although the chart says stable: (a) the Hopf curve (solid where
    subcritical, dashed where supercritical) with the fold and grazing curves of cycles, the
    Bautin point and the cusp, and the bistable region between the Hopf and fold curves shaded;
    (b) that window's width in sigma2 against v_b, with the sweeps' coexistence at the paper's
    v_b."""
    vb0, _, mark = _study(summary)
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.6))
    hopf = os.path.join(folder, "hopf_curve.csv")
    hx = hy = None
    if os.path.exists(hopf):
        _, (hx, hy, crit) = read_csv(hopf)
        order = np.argsort(hy)
        hx, hy, crit = hx[order], hy[order], crit[order]
        for sel, ls, what in ((crit > 0, "-", "Hopf, subcritical"), (crit < 0, "--", "Hopf, supercritical")):
            ax.plot(np.where(sel, hx, np.nan), hy, ls, color="C0", lw=1.6, label=what)
    cycle_curves_overlay(ax, folder, summary.get("cycle_curves", {}),
                         hx if hx is not None else [], hy if hy is not None else [])
    win = os.path.join(folder, "bistable_window.csv")
    if os.path.exists(win):
        _, (wv, wh, wf, ww) = read_csv(win)
        if len(wv):
            bx.semilogy(wv, ww, ".-", color="C3", label="fold - Hopf point (at the fold curve's points)")
    co = summary.get("coexistence")
    if co:
        bx.plot([vb0, vb0], [co["to"] - co["from"], co["to"] - co["from"]], "s", color="k",
                label="sweeps' coexistence at v_b = %g" % vb0)
    ax.set_xlabel("sigma2 [N*s/m]")
    ax.set_ylabel("vb [m/s]")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title("Hopf, fold and grazing curves")
    bx.set_xlabel("vb [m/s]")
    bx.set_ylabel("width of the bistable window in sigma2 [N*s/m]")
    bx.legend(loc="best", fontsize=8)
    bx.set_title("Bistable window")
    fig.tight_layout()
    save(fig, os.path.join(folder, "fig10_bistability"))


def reproduce(folder):
    """Draw every figure of ``stickslip reproduce`` from the data in ``folder`` (one function per
    figure above; each takes the folder and its summary.json)."""
    plt.rcParams.update(STYLE)
    with open(os.path.join(folder, "summary.json")) as f:
        summary = json.load(f)
    for draw in (reproduce_fig2_fig3, reproduce_fig4, reproduce_fig8_fig9, reproduce_fig5_fig7,
                 reproduce_bifurcation_diagram, reproduce_fig10_bistability):
        draw(folder, summary)


def basin(folder):
    """The figures of a folder written by ``stickslip basin``."""
    with open(os.path.join(folder, "summary.json")) as f:
        summary = json.load(f)
    header, cols = read_csv(os.path.join(folder, "samples.csv"))
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots()
        basin_fractions(ax, summary)
        ax.set_title("Basin stability, %d samples per value" % summary["samples"])
        save(fig, os.path.join(folder, "basin_fractions"))
        # The plane at the value where the basins are most mixed (the largest fraction smallest).
        pts = summary["points"]
        k = min(range(len(pts)), key=lambda i: max([a["fraction"] for a in pts[i]["attractors"]] + [0.0]))
        value = pts[k]["param_value"]
        fig, ax = plt.subplots()
        basin_plane(ax, header, cols, summary["plane"], value=value)
        ax.set_title("Basins" + ("" if value is None else " at %s = %g" % (summary["param"], value)))
        save(fig, os.path.join(folder, "basin_plane"))


def map_folder(folder):
    """The figure of a folder written by ``stickslip map``."""
    with open(os.path.join(folder, "summary.json")) as f:
        summary = json.load(f)
    header, cols = read_csv(os.path.join(folder, "map.csv"))
    bh, bc = read_csv(os.path.join(folder, "boundaries.csv"))
    bounds = []
    if len(bc[0]):
        for b in np.unique(bc[2]):
            m = bc[2] == b
            bounds.append((bc[0][m], bc[1][m]))
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots()
        amp_header = [h for h in header if h.split(" [")[0] == "amplitude"][0]
        attractor_map(ax, cols[0], cols[1], column_named(header, cols, "kind"),
                      column_named(header, cols, "amplitude"),
                      bounds, xlabel=header[0], ylabel=header[1], logx=summary["x"]["log"], logy=summary["y"]["log"],
                      amplitude_label="cycle " + amp_header)
        ax.set_title("Attractor map (%d cycle, %d equilibrium, %d undecided cells)"
                     % (summary["cycle"], summary["equilibrium"], summary["undecided"]))
        save(fig, os.path.join(folder, "attractor_map"))


def cycles_folder(folder):
    """The figure of a folder written by ``stickslip cycles``: amplitude and period along the branch
    (stable solid, unstable dashed; pure slip, past grazing with v_r reversing, and stick-slip
    cycles with a stick segment each in their own colour) with the special points by type."""
    with open(os.path.join(folder, "summary.json")) as f:
        summary = json.load(f)
    header, cols = read_csv(os.path.join(folder, "cycles.csv"))
    names = [h.split(" [")[0] for h in header]
    x = cols[0]
    amp, period = cols[names.index("amplitude")], cols[names.index("period")]
    stable = cols[names.index("stable")] > 0.5
    stick = cols[names.index("stick_time")] > 0 if "stick_time" in names else np.zeros(len(x), bool)
    reverses = cols[names.index("crossings")] > 0 if "crossings" in names else np.zeros(len(x), bool)
    markers = {"fold": "o", "period_doubling": "s", "torus": "^", "grazing": "D",
               "grazing_sliding": "D", "sequence_change": "X", "crossing_sliding": "P", "branch_point": "*",
               "adding_sliding": "v", "switching_sliding": ">"}
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, 2, figsize=(11, 4.4))
        for ax, y, label in ((axes[0], amp, "amplitude of x (half peak-to-peak)"), (axes[1], period, "period")):
            # Pure slip (v_r keeps its sign), v_r reversing (past grazing: the smooth laws' stick-slip;
            # a forced Coulomb contact's non-stop motion) and, with contacts that stick, cycles with
            # stick segments.
            for part, colour, what in ((~stick & ~reverses, "C0", "pure slip"),
                                       (~stick & reverses, "C2", "v_r reverses"),
                                       (stick, "C3", "stick-slip (stick segments)")):
                if not part.any():
                    continue
                for mask, ls, st in ((stable, "-", "stable"), (~stable, "--", "unstable")):
                    # one line per stretch: a point outside the part breaks it (NaN)
                    seg = np.where(part & mask, y, np.nan)
                    if np.isfinite(seg).any():
                        ax.plot(x, seg, ls, color=colour, lw=1.4, label=f"{what}, {st}")
            labels = []
            for sp in summary.get("special_points", []):
                v = sp["period"] if y is period else sp["amplitude"]
                ax.plot([sp["value"]], [v], markers.get(sp["type"], "D"), color="C4", ms=7)
                labels.append((sp["value"], v, sp["type"].replace("_", "-")))
            annotate_points(ax, labels)
            # A period fixed by the forcing: its value, not an offset and rounding-level ticks.
            finite = y[np.isfinite(y)]
            if y is period and finite.size and np.ptp(finite) <= 1e-9 * abs(finite.mean()):
                ax.ticklabel_format(axis="y", useOffset=False)
                ax.set_ylim(0.99 * finite.mean(), 1.01 * finite.mean())
            ax.set_xlabel(header[0])
            ax.set_ylabel(label + (" [" + header[names.index("amplitude" if y is amp else "period")].split(" [")[1]
                                   if " [" in header[names.index("amplitude" if y is amp else "period")] else ""))
            ax.legend(loc="best")
        fig.suptitle("Cycle branch in %s (%d points, %s)" % (summary["param"], len(x), summary["status"]))
        fig.tight_layout()
        save(fig, os.path.join(folder, "cycle_branch"))


def cycle_curve_folder(folder):
    """The figure of a folder written by ``stickslip cycle-curve``: the curve in the (x, y) plane
    with its seed and its codimension-two points (Bautin ends, cusps of cycles, fold-grazing)."""
    with open(os.path.join(folder, "summary.json")) as f:
        summary = json.load(f)
    curve = summary["curves"][0]
    stem = curve["type"] + "_curve"
    header, cols = read_csv(os.path.join(folder, stem + ".csv"))
    x, y = cols[0], cols[1]
    markers = {"bautin": "o", "cusp": "v", "fold_grazing": "D"}
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(6.4, 4.8))
        ax.plot(x, y, "-", color="C1", lw=1.6, label=curve["type"].replace("_", " ") + " of cycles")
        seed = curve["points"][curve["seed"]["curve_index"]]
        ax.plot([seed["x"]], [seed["y"]], "x", color="k", ms=7, label="seed")
        for sp in curve["special_points"]:
            ax.plot([sp["x"]], [sp["y"]], markers.get(sp["type"], "s"), color="C3", ms=7)
        annotate_points(ax, [(sp["x"], sp["y"], sp["type"].replace("_", " ")) for sp in curve["special_points"]],
                        xytext=(6, 4))
        ax.set_xlabel(header[0])
        ax.set_ylabel(header[1])
        ax.legend(loc="best")
        ax.set_title("%s curve (%d points; ends: %s)" % (curve["type"].replace("_", " "), len(x), curve["end"]))
        fig.tight_layout()
        save(fig, os.path.join(folder, stem))


def chart_folder(folder):
    """The figure of a folder written by ``stickslip chart --cycles`` (or ``--map DIR``): the region
    map with its Hopf boundaries (sub- and supercritical), the fold and grazing curves of cycles
    with their Bautin point and cusp, the bistable region between the Hopf curve and the fold
    curve shaded, and a map's cycle cells under it."""
    with open(os.path.join(folder, "summary.json")) as f:
        summary = json.load(f)
    header, xs, ys, labels, branches = read_chart(os.path.join(folder, "region_map.csv"),
                                                  os.path.join(folder, "boundaries.csv"))
    hopf_x = [b[0] for b in branches]
    hopf_y = [b[1] for b in branches]
    bautin = [(f"Bautin point ({sp['x']:.4f}, {sp['y']:.4e})", sp["x"], sp["y"], "*")
              for sp in summary.get("special_points", []) if sp.get("type") == "bautin"]
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(7.2, 5.4))
        stability_chart(ax, xs, ys, labels, branches, xlabel=header[0], ylabel=header[1],
                        title="Stability chart with the curves of cycles", bautin=bautin)
        md = summary.get("map_dir")
        if md and os.path.exists(os.path.join(md, "map.csv")):
            mh, mc = read_csv(os.path.join(md, "map.csv"))
            cyc = mc[2] == 1
            ax.scatter(mc[0][cyc], mc[1][cyc], s=6, marker="s", color="C4", alpha=0.5, lw=0,
                       label="map: a stick-slip cycle reached", zorder=1)
        hx = np.concatenate(hopf_x) if hopf_x else np.array([])
        hy = np.concatenate(hopf_y) if hopf_y else np.array([])
        cycle_curves_overlay(ax, folder, summary.get("cycle_curves") or {}, hx, hy)
        ax.legend(loc="best", fontsize=7)
        fig.tight_layout()
        save(fig, os.path.join(folder, "stability_chart"))


def main(argv):
    kinds = {"reproduce": reproduce, "basin": basin, "map": map_folder, "cycles": cycles_folder,
             "cycle_curve": cycle_curve_folder, "chart": chart_folder}
    if len(argv) != 3 or argv[1] not in kinds:
        print("usage: plot.py reproduce|basin|map|cycles|cycle_curve|chart DIR", file=sys.stderr)
        return 2
    kinds[argv[1]](argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
