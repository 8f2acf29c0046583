"""stickslip.cycle_curve: the grazing curve of the paper's model over a short stretch of vb (fast),
its arrays and special points, parity with the CLI's `cycle-curve --json`, and bad input."""
import numpy as np
import pytest

import stickslip as ss
from conftest import cli_error, cli_json, respelled, without_run_metadata


def short_curve():
    return ss.cycle_curve(ss.Parameters(), type="grazing", y_range=(1.74e-3, 1.76e-3), ntst=100)


def without_timing(summary):
    s = without_run_metadata(summary)
    s["curves"][0].pop("seconds")
    return s


def test_the_grazing_curve_touches_v_r_zero_along_the_window():
    c = short_curve()
    assert c.type == "grazing" and c.end_status == "edge/edge", c
    assert len(c) >= 3 and c.x.shape == c.y.shape == (len(c),)
    assert np.all(np.abs(c.min_vr) < 1e-11)  # m/s; v_b = 1.75e-3 (the secant in s stops at 1e-12 in s)
    assert c.y.min() == 1.74e-3 and c.y.max() == 1.76e-3
    # sigma2 falls as vb grows (the canard's plateau, about 86.905 at vb = 1.75e-3)
    order = np.argsort(c.y)
    assert np.all(np.diff(c.x[order]) < 0)
    assert abs(np.interp(1.75e-3, c.y[order], c.x[order]) - 86.905) < 0.01


def test_parity_with_cli():
    py = short_curve().to_json()
    cli = cli_json("cycle-curve", "--type", "grazing", "--y-range", "0.00174:0.00176", "--ntst", "100")
    assert without_timing(py) == without_timing(cli)


def test_bad_input_raises_the_cli_message():
    with pytest.raises(ValueError) as e:
        ss.cycle_curve(ss.Parameters(), type="bogus")
    assert str(e.value) == respelled(cli_error("cycle-curve", "--type", "bogus"), [("--type bogus", "type=bogus")])
