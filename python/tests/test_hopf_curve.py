"""stickslip.hopf_curve: the Hopf curve through the paper's S2 in (sigma2, vb) with its Bautin
point (README: (100.6989, 1.6006e-3)), arrays, exceptions, parity with `stickslip hopf-curve`."""
import numpy as np
import pytest

import stickslip as ss
from conftest import cli_error, cli_json, respelled, without_run_metadata


def test_curve_through_s2_and_its_bautin_point():
    c = ss.hopf_curve()
    n = len(c)
    assert n > 10 and c.end_status == "edge" and not c.closed
    assert c.points.shape == (n, 2) and c.omega.shape == c.first_lyapunov.shape == (n,)
    for a in (c.points, c.omega, c.first_lyapunov):
        assert a.dtype == np.float64 and not a.flags.writeable and not a.flags.owndata
    assert (c.x_param, c.y_param) == ("sigma2", "vb") and len(c.criticality) == n
    # Every point is a Hopf point: Delta_2 = 0 there (relative to l1 l2), checked by analyze().
    for k in (0, n // 2, n - 1):
        x, y = c.points[k]
        a = ss.analyze(ss.Parameters(sigma2=x, vb=y))
        assert abs(a.hurwitz[1]) < 1e-6 * abs(a.coefficients[1] * a.coefficients[2])
    # The Bautin point: l1 changes sign there (README, docs/lyapunov.md).
    assert len(c.bautin) == 1
    b = c.bautin[0]
    assert b["type"] == "bautin" and abs(b["x"] - 100.6989) < 1e-3 and abs(b["y"] - 1.6006e-3) < 1e-7
    l1 = c.first_lyapunov
    assert np.nanmin(l1) < 0 < np.nanmax(l1)


@pytest.mark.parametrize("kwargs,cli", [
    ({}, []),
    (dict(max_step=0.02, y_range=(1.2e-3, 2.5e-3)), ["--max-step", "0.02", "--y-range", "1.2e-3:2.5e-3"]),
])
def test_parity_with_cli(kwargs, cli):
    py = ss.hopf_curve(**kwargs).to_json()
    assert without_run_metadata(py) == without_run_metadata(cli_json("hopf-curve", *cli))


def test_parity_with_cli_on_a_chain():
    m = ss.Model("belt_chain", blocks=2)
    py = ss.hopf_curve(model=m).to_json()
    ref = cli_json("hopf-curve", "--model", "belt_chain", "--model-option", "blocks=2")
    assert without_run_metadata(py) == without_run_metadata(ref)
    assert py["model"]["name"] == "belt_chain"


@pytest.mark.parametrize("kwargs,cli,spellings", [
    (dict(max_step=0.5), ["--max-step", "0.5"],
     [("--max-step 0.5", "max_step=0.5"), ("max-step <=", "max_step <=")]),
    (dict(seed=(300, 1.75e-3)), ["--seed-x", "300"], [("--seed-x 300 --seed-y 0.00175", "seed=(300, 0.00175)")]),
    (dict(x="nope"), ["--x", "nope"], []),
    (dict(x_range=(10.0, 5.0)), ["--x-range", "10:5"],
     [("--seed-x 86.7572258123068 --seed-y 0.00175", "seed=(86.7572258123068, 0.00175)")]),
])
def test_bad_input_raises_the_cli_message_naming_the_argument(kwargs, cli, spellings):
    with pytest.raises(ss.InputError) as e:
        ss.hopf_curve(**kwargs)
    assert str(e.value) == respelled(cli_error("hopf-curve", *cli), spellings)
