"""stickslip.analyze: values against the paper's closed forms (docs/model.md), arrays (shapes, dtypes,
read-only views), and parity with `stickslip analyze --json`."""
import math

import numpy as np
import pytest

import stickslip as ss
from conftest import cli_error, cli_json, without_run_metadata


def closed_form(p):
    """docs/model.md, Eqs. 5 and 12 (delta = 1): equilibrium and l2, l1, l0 written out by hand."""
    beta = p.vb / p.vs
    alpha = (p.Fs - p.Fc) / p.Fc
    e = math.exp(-beta)
    g = p.Fc * (1 + alpha * e)
    l2 = p.sigma2 / p.m + (p.vb / g) * (p.sigma0 - p.sigma1 * p.Fc * alpha * e / (p.m * p.vs))
    l1 = p.k / p.m + (p.sigma0 * p.vb / (p.m * g)) * (p.sigma2 - p.Fc * alpha * e / p.vs)
    l0 = p.sigma0 * p.k * p.vb / (p.m * g)
    eq = ((g + p.sigma2 * p.vb) / p.k, 0.0, g / p.sigma0)
    return eq, (1.0, l2, l1, l0)


@pytest.mark.parametrize("sigma2,stable", [(100.0, True), (50.0, False)])  # paper S1, S3
def test_values_match_closed_form(sigma2, stable):
    p = ss.Parameters(sigma2=sigma2)
    a = ss.analyze(p)
    eq, coeffs = closed_form(p)
    np.testing.assert_allclose(a.equilibrium, eq, rtol=1e-13, atol=1e-300)
    np.testing.assert_allclose(a.coefficients, coeffs, rtol=1e-11)
    l2, l1, l0 = coeffs[1:]
    np.testing.assert_allclose(a.hurwitz, [l2, l1 * l2 - l0, l0 * (l1 * l2 - l0)], rtol=1e-9)
    # Jacobian structure (docs/model.md Eq. 8): first row (0, 1, 0), j21 = -k/m, j31 = 0.
    np.testing.assert_array_equal(a.jacobian[0], [0.0, 1.0, 0.0])
    assert a.jacobian[1, 0] == -p.k / p.m and a.jacobian[2, 0] == 0.0
    # The eigenvalues are roots of the closed-form polynomial (an independent check of both).
    np.testing.assert_allclose(np.polyval(coeffs, a.eigenvalues), 0, atol=1e-6 * l0)
    assert a.stable is stable
    assert (a.failed_condition is None) == stable
    assert (a.eigenvalues.real.max() < 0) == stable


def test_arrays_are_readonly_views():
    a = ss.analyze(ss.Parameters(sigma2=50))
    for name, shape, dtype in [("equilibrium", (3,), np.float64), ("jacobian", (3, 3), np.float64),
                               ("coefficients", (4,), np.float64), ("hurwitz", (3,), np.float64),
                               ("eigenvalues", (3,), np.complex128)]:
        arr = getattr(a, name)
        assert arr.shape == shape and arr.dtype == dtype, name
        assert not arr.flags.writeable and not arr.flags.owndata, name
        with pytest.raises(ValueError):
            arr[0] = 1
    # The view keeps the result alive after the last reference to it is gone.
    jac = ss.analyze(ss.Parameters(sigma2=50)).jacobian
    np.testing.assert_array_equal(jac, a.jacobian)
    # Eigen's column-major storage is seen through strides, not transposed.
    assert a.jacobian[0, 1] == 1.0 and a.jacobian[1, 0] == -100.0


def test_conditions_and_repr():
    a = ss.analyze(ss.Parameters(sigma2=50))
    names = [c.name for c in a.conditions]
    assert names == ["l0 > 0", "l1 > 0", "l2 > 0", "Delta_2 > 0"]
    # At S3 (sigma2 = 50) l1 = k/m + (sigma0 vb / (m g)) (sigma2 - Fc alpha e^-beta / vs) < 0
    # (docs/model.md Eq. 12: sigma2 - 86.9 < 0 dominates k/m), so l1 > 0 is the first to fail.
    assert a.failed_condition == "l1 > 0" and not a.conditions[1].holds
    assert "unstable (l1 > 0 fails)" in repr(a)
    assert "stable" in repr(ss.analyze(ss.Parameters(sigma2=100)))


@pytest.mark.parametrize("sets", [[], ["sigma2=86.76"], ["sigma2=50", "delta=2"], ["vb=3e-3", "Fs=2"]])
def test_parity_with_cli(sets):
    p = ss.Parameters(**{s.split("=")[0]: float(s.split("=")[1]) for s in sets})
    args = ["analyze"] + [x for s in sets for x in ("--set", s)]
    assert without_run_metadata(ss.analyze(p).to_json()) == without_run_metadata(cli_json(*args))


def test_no_equilibrium_raises_the_cli_message():
    with pytest.raises(ValueError) as e:
        ss.analyze(ss.Parameters(vb=0))
    assert str(e.value) == cli_error("analyze", "--set", "vb=0")
