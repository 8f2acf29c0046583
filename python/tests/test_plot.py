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


def test_basin_fractions_of_one_point_are_bars_with_their_standard_errors():
    # A study without a parameter: one bar per attractor and one for the undecided samples, each
    # with its binomial standard error sqrt(f (1 - f) / n).
    summary = {"param": "", "samples": 100, "points": [
        {"param_value": None, "samples": 100, "undecided": 0.1, "attractors": [
            {"label": 0, "kind": "equilibrium", "fraction": 0.6, "standard_error": 0.049},
            {"label": 1, "kind": "cycle", "fraction": 0.3, "standard_error": 0.046}]}]}
    fig, ax = plt.subplots()
    ss.plot.basin_fractions(ax, summary)
    bars = [p for p in ax.patches if p.get_width() > 0]
    assert [round(b.get_height(), 12) for b in bars] == [0.6, 0.3, 0.1]
    assert [t.get_text() for t in ax.get_xticklabels()] == ["equilibrium", "cycle 1", "undecided"]
    # The error bars' half lengths: the summary's errors, and the undecided fraction's own.
    caps = [c for c in ax.containers if hasattr(c, "errorbar") and c.errorbar is not None]
    segs = caps[0].errorbar.lines[2][0].get_segments()
    np.testing.assert_allclose([s[1][1] - s[0][1] for s in segs], [2 * 0.049, 2 * 0.046, 2 * np.sqrt(0.09 / 100)])
    plt.close(fig)


def test_the_attractor_maps_colour_scale_is_linear_within_a_decade_and_every_region_is_in_the_legend():
    from matplotlib.colors import LogNorm
    x = np.repeat([1.0, 2.0, 3.0], 2)
    y = np.tile([1.0, 2.0], 3)
    kind = np.array([0, 1, 1, 2, 1, 0])
    for amplitudes, log in (([0, 1.0, 2.2, 0, 1.5, 0], False), ([0, 1.0, 220.0, 0, 1.5, 0], True)):
        fig, ax = plt.subplots()
        ss.plot.attractor_map(ax, x, y, kind, np.array(amplitudes, dtype=float), amplitude_label="cycle amplitude [m]")
        mesh = [c for c in ax.collections if c.get_cmap().name == "viridis"][0]
        assert isinstance(mesh.norm, LogNorm) == log, amplitudes
        names = [t.get_text() for t in ax.get_legend().get_texts()]
        assert names == ["equilibrium", "undecided", "cycle (colour: amplitude)"], names
        assert fig.axes[-1].get_ylabel() == "cycle amplitude [m]"
        plt.close(fig)


def test_an_empty_csv_cell_reads_as_nan(tmp_path):
    # basin's samples.csv without a parameter: param_value cells are empty (a value that does not
    # exist), not "nan".
    path = tmp_path / "samples.csv"
    path.write_text("param_value,sample,x [m]\n,0,0.5\n,1,0.25\n")
    header, cols = ss.plot.read_csv(str(path))
    assert header == ["param_value", "sample", "x [m]"]
    assert np.isnan(cols[0]).all()
    np.testing.assert_array_equal(cols[2], [0.5, 0.25])
