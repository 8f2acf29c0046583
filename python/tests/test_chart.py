"""stickslip.chart / region_map: labels against analyze(), shapes and dtypes, views, parity with
`stickslip chart --json`, exceptions."""
import numpy as np
import pytest

import stickslip as ss
from conftest import cli_error, cli_json, respelled, without_run_metadata

SMALL = dict(x="sigma2", x_range=(0.0, 200.0), y="vb", y_range=(1e-3, 3e-3), nx=21, ny=11)


def test_labels_agree_with_analyze_pointwise():
    p = ss.Parameters()
    c = ss.chart(p, **SMALL)
    assert c.labels.shape == (11, 21) and c.labels.dtype == np.int8
    assert c.x.shape == (21,) and c.y.shape == (11,)
    # Independent of the chart code: analyze() at a few cells gives the same verdict.
    for j, i in [(0, 0), (5, 10), (10, 20), (3, 17), (8, 2)]:
        a = ss.analyze(p.replace(sigma2=c.x[i], vb=c.y[j]))
        expected = 0 if a.stable else 1 + [x.name for x in a.conditions].index(a.failed_condition)
        assert c.labels[j, i] == expected, (i, j)
    assert ss.label_name(0) == "stable"
    assert ss.label_name(4) == "unstable: Delta_2 > 0 fails"


def test_views_and_boundaries():
    c = ss.chart(ss.Parameters(), **SMALL)
    assert not c.labels.flags.writeable and not c.labels.flags.owndata
    assert len(c.boundaries) >= 1
    b = c.boundaries[0]
    assert b.kind == "hopf" and b.points.ndim == 2 and b.points.shape[1] == 2
    assert b.points.dtype == np.float64 and not b.points.flags.owndata
    # On the Hopf boundary Delta_2 = l1 l2 - l0 vanishes (hurwitz[1]; relative to l1 l2).
    x, y = b.points[len(b.points) // 2]
    a = ss.analyze(ss.Parameters(sigma2=x, vb=y))
    assert abs(a.hurwitz[1]) < 1e-6 * abs(a.coefficients[1] * a.coefficients[2])
    pts = b.points
    del c, b  # the view keeps the chart alive
    assert np.isfinite(pts).all()


def test_region_map_is_the_chart_labels():
    c = ss.chart(ss.Parameters(), **SMALL, boundaries=False)
    assert c.boundaries == []
    r = ss.region_map(ss.Parameters(), **SMALL, threads=2)
    assert r.dtype == np.int8 and r.shape == (11, 21) and r.flags.owndata is False
    np.testing.assert_array_equal(r, c.labels)
    # Splitting the rows over C++ threads does not change a label.
    np.testing.assert_array_equal(ss.region_map(ss.Parameters(), **SMALL, threads=1), r)


@pytest.mark.parametrize("extra,cli", [
    ({}, []),
    (dict(log_y=True, y_range=(5e-4, 5e-3)), ["--log-y", "--y-range", "5e-4:5e-3"]),
    (dict(x="Fs", x_range=(1.0, 3.0), y="sigma2", y_range=(0.0, 150.0)),
     ["--x", "Fs", "--x-range", "1:3", "--y", "sigma2", "--y-range", "0:150"]),
])
def test_parity_with_cli(extra, cli):
    args = dict(SMALL, **extra)
    py = ss.chart(ss.Parameters(), **args).to_json()
    base = ["--nx", "21", "--ny", "11"]
    ref = cli_json("chart", *base, *cli)
    assert without_run_metadata(py) == without_run_metadata(ref)


@pytest.mark.parametrize("args,cli,spellings", [
    (dict(nx=1), ["--nx", "1"], [("--nx 1 --ny 201", "nx=1, ny=201")]),
    (dict(y="sigma2"), ["--y", "sigma2"], []),
    (dict(x_range=(10.0, 5.0)), ["--x-range", "10:5"], [("--x-range", "x_range")]),
    # no equilibrium at vb = 0
    (dict(y_range=(0.0, 1e-3)), ["--y-range=0:1e-3"], [("--y-range", "y_range")]),
])
def test_bad_input_raises_the_cli_message_naming_the_argument(args, cli, spellings):
    with pytest.raises(ValueError) as e:
        ss.chart(ss.Parameters(), **args)
    assert str(e.value) == respelled(cli_error("chart", *cli), spellings)
