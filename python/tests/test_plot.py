"""stickslip.plot (the drawing code of `stickslip reproduce`) draws straight from the binding
results: the arrays have the shapes it expects and end up in the figure unchanged."""
import numpy as np
import pytest

import stickslip as ss

plt = pytest.importorskip("matplotlib.pyplot")


def test_stability_chart_from_chart_result():
    c = ss.chart(ss.Parameters(), nx=31, ny=21)
    fig, ax = plt.subplots()
    ss.plot.stability_chart(ax, c.x, c.y, c.labels,
                            [(b.points[:, 0], b.points[:, 1]) for b in c.boundaries])
    lines = ax.get_lines()
    assert len(lines) == len(c.boundaries) >= 1
    np.testing.assert_array_equal(lines[0].get_xydata(), c.boundaries[0].points)
    mesh = ax.collections[0].get_array().reshape(c.labels.shape)
    np.testing.assert_array_equal(mesh, (c.labels == 0).astype(float))
    plt.close(fig)


def test_eigenvalue_parts_from_track():
    t = ss.eigenvalues(ss.Parameters(), "sigma2", 0, 200, n=51)
    h = ss.hopf_points(ss.Parameters())
    fig, ax = plt.subplots()
    ss.plot.eigenvalue_parts(ax, t.values, t.roots, part="imag", mark=h.values[0])
    curves = [l for l in ax.get_lines() if l.get_label().startswith("lambda_")]
    assert len(curves) == t.roots.shape[1]
    for i, line in enumerate(curves):
        np.testing.assert_array_equal(line.get_ydata(), t.roots[:, i].imag)
    plt.close(fig)


def test_phase_portrait_from_simulation():
    p = ss.Parameters(sigma2=50)  # S3: stick-slip
    r = ss.simulate(p, t_end=5, output_step=1e-2)
    xe = ss.analyze(p).equilibrium[0]
    fig, ax = plt.subplots()
    ss.plot.phase_portrait(ax, r.x - xe, r.y, t=r.t, v_belt=p.vb, tail=1)
    traj = ax.get_lines()[0]
    np.testing.assert_array_equal(traj.get_xdata(), r.x - xe)
    np.testing.assert_array_equal(traj.get_ydata(), r.y)
    plt.close(fig)


def test_bifurcation_diagram_from_sweep_and_branch():
    p = ss.Parameters()
    s = ss.sweep(p, "sigma2", 80, 95, n=4, direction="up", t_end=20)
    b = ss.cycles(p, "sigma2", from_hopf=86.76, to=86.8, ntst=20, ds=1e-3)
    fig, ax = plt.subplots()
    ss.plot.bifurcation_diagram(ax, sweep_up=(s.value, s.amplitude), hopf=b.hopf.value,
                                param_range=(80, 95), branches=[(b.param, b.amplitude, b.stable)])
    by_label = {l.get_label(): l for l in ax.get_lines()}
    np.testing.assert_array_equal(by_label["simulation, sweep up"].get_xdata(), s.value)
    # The small cycles are unstable (subcritical, l1 > 0): drawn dashed, all of them.
    dashed = by_label["cycles, unstable"]
    assert dashed.get_linestyle() == "--"
    np.testing.assert_array_equal(dashed.get_ydata(), b.amplitude)
    plt.close(fig)
