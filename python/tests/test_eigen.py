"""stickslip.eigenvalues: tracked branches (paper Figs. 8, 9), shapes, parity with `eigen --json`."""
import numpy as np
import pytest

import stickslip as ss
from conftest import cli_error, cli_json, without_run_metadata


def test_tracks_are_the_analyze_spectra():
    t = ss.eigenvalues(ss.Parameters(), "sigma2", 0, 200, n=101)
    assert t.values.shape == (101,) and t.roots.shape == (101, 3)
    assert t.roots.dtype == np.complex128 and not t.roots.flags.writeable
    for k in (0, 37, 100):
        a = ss.analyze(ss.Parameters(sigma2=t.values[k]))
        np.testing.assert_allclose(np.sort_complex(t.roots[k]), np.sort_complex(a.eigenvalues),
                                   rtol=1e-12)
    # docs/model.md / paper Fig. 8: a complex pair crosses the imaginary axis near sigma2 = 86.76
    # while the real root stays negative.
    re = t.roots.real
    crossing = [i for i in range(3) if re[:, i].max() > 0 and re[:, i].min() < 0]
    assert len(crossing) == 2
    k = np.where(np.diff(np.sign(re[:, crossing[0]])) != 0)[0][0]
    assert t.values[k] <= 86.76 <= t.values[k + 1]
    real_root = [i for i in range(3) if i not in crossing][0]
    assert (re[:, real_root] < 0).all()


def test_parity_with_cli():
    py = ss.eigenvalues(ss.Parameters(), "sigma2", 0, 200, n=401).to_json()
    assert without_run_metadata(py) == without_run_metadata(cli_json("eigen"))
    py = ss.eigenvalues(ss.Parameters(sigma2=50), "vb", 1e-4, 1e-2, n=50, log=True).to_json()
    ref = cli_json("eigen", "--set", "sigma2=50", "--param", "vb", "--from", "1e-4", "--to", "1e-2",
                   "--n", "50", "--log")
    assert without_run_metadata(py) == without_run_metadata(ref)


def test_bad_range():
    with pytest.raises(ValueError) as e:
        ss.eigenvalues(ss.Parameters(), "sigma2", 5, 1)
    assert str(e.value) == cli_error("eigen", "--from", "5", "--to", "1")
