"""stickslip.hopf_points: the paper's Hopf point, arrays, exceptions, parity with the CLI."""
import numpy as np
import pytest

import stickslip as ss
from conftest import cli_error, cli_json, respelled, without_run_metadata


def test_paper_hopf_point():
    # Paper Sec. 4.2 / docs/model.md: at vb = 1.75e-3 the boundary point S2 is sigma2 = 86.76.
    s = ss.hopf_points(ss.Parameters(vb=1.75e-3), "sigma2", 0, 200, n=2001)
    assert len(s) == 1 and s.points[0].is_hopf
    h = s.points[0]
    assert h.param == "sigma2" and abs(h.value - 86.76) < 5e-3
    assert abs(h.delta) < 1e-6 * abs(h.transversality)
    # At the point the critical pair is on the imaginary axis with frequency omega.
    crit = h.eigenvalues[np.argmin(abs(h.eigenvalues.real))]
    assert abs(crit.real) < 1e-6 * abs(crit.imag) and abs(abs(crit.imag) - h.omega) < 1e-9 * h.omega
    # Independent check: analyze() just below and above changes stability (Delta_2 changes sign).
    below = ss.analyze(ss.Parameters(sigma2=h.value * (1 - 1e-6)))
    above = ss.analyze(ss.Parameters(sigma2=h.value * (1 + 1e-6)))
    assert below.stable != above.stable


def test_arrays_and_attributes():
    s = ss.hopf_points(ss.Parameters(), "sigma2", 0, 200, n=501)
    for arr in (s.values, s.omega, s.transversality):
        assert arr.shape == (1,) and arr.dtype == np.float64 and not arr.flags.writeable
    assert s.values[0] == s.points[0].value
    assert s.points[0].eigenvalues.dtype == np.complex128 and s.points[0].eigenvalues.shape == (3,)
    assert s.evaluations >= 501 and s.range == (0.0, 200.0) and s.n == 501 and not s.log
    assert "1 Hopf point(s)" in repr(s)


def test_empty_scan():
    s = ss.hopf_points(ss.Parameters(), "sigma2", 100, 200, n=11)
    assert len(s) == 0 and s.values.shape == (0,) and s.rejected == []


@pytest.mark.parametrize("args,cli", [
    (dict(param="sigma2", start=0, stop=200, n=2001), []),
    (dict(param="vb", start=1e-4, stop=1e-2, n=3001, log=True),
     ["--param", "vb", "--from", "1e-4", "--to", "1e-2", "--n", "3001", "--log"]),
    (dict(param="sigma1", start=0, stop=1000, n=1001, rel_tol=1e-10),
     ["--param", "sigma1", "--from", "0", "--to", "1000", "--n", "1001", "--rel-tol", "1e-10"]),
])
def test_parity_with_cli(args, cli):
    py = ss.hopf_points(ss.Parameters(), **args).to_json()
    assert without_run_metadata(py) == without_run_metadata(cli_json("hopf", *cli))


@pytest.mark.parametrize("args,cli,spellings", [
    (dict(start=10, stop=5), ["--from", "10", "--to", "5"], []),
    (dict(n=1), ["--n", "1"], []),
    (dict(start=-1), ["--from", "-1"], []),
    # vb = 0: no isolated equilibrium (a continuum at rest)
    (dict(param="vb", start=0, stop=1e-3), ["--param", "vb", "--from", "0", "--to", "1e-3"], []),
    (dict(start=0, log=True), ["--from", "0", "--log"], []),
    (dict(param="nope"), ["--param", "nope"], []),
    (dict(rel_tol=0.5), ["--rel-tol", "0.5"], [("--rel-tol 0.5", "rel_tol=0.5"), ("rel-tol <", "rel_tol <")]),
])
def test_bad_input_raises_the_cli_message_naming_the_argument(args, cli, spellings):
    with pytest.raises(ValueError) as e:
        ss.hopf_points(ss.Parameters(), **args)
    assert str(e.value) == respelled(cli_error("hopf", *cli), spellings)
