"""stickslip.sweep: per-point arrays, exceptions, parity with the CLI's `sweep --json`."""
import numpy as np
import pytest

import stickslip as ss
from conftest import cli_error, cli_json, respelled, without_run_metadata


def test_sweep_across_s2():
    # sigma2 = 70 (left of S2 = 86.76: stick-slip cycle) and 100 (right: stable equilibrium).
    s = ss.sweep(ss.Parameters(), "sigma2", 70, 100, n=2, t_end=60)
    assert len(s) == 2 and s.param == "sigma2"
    np.testing.assert_array_equal(s.value, [70, 100])
    for a, dt in ((s.value, np.float64), (s.amplitude, np.float64), (s.attractor, np.int8),
                  (s.failed, np.bool_), (s.up, np.int8)):
        assert a.shape == (2,) and a.dtype == dt and not a.flags.writeable
    assert list(s.attractor) == [1, 0] and not s.failed.any() and list(s.up) == [1, 1]
    assert s.amplitude[0] > 0 and s.amplitude[1] == 0 and np.isnan(s.period[1])


def test_parity_with_cli():
    py = ss.sweep(ss.Parameters(), "sigma2", 60, 100, n=3, direction="both", t_end=20).to_json()
    cli = cli_json("sweep", "--from", "60", "--to", "100", "--n", "3", "--direction", "both",
                   "--t-end", "20")
    assert without_run_metadata(py) == without_run_metadata(cli)
    assert len(py["points"]) == 6


@pytest.mark.parametrize("args,cli,spellings", [
    (dict(n=1), ["--n", "1"], [("--n 1", "n=1")]),
    (dict(start=50, stop=50), ["--from", "50", "--to", "50"],
     [("--from 50 --to 50", "start=50, stop=50"), ("from != to", "start != stop")]),
    (dict(direction="sideways"), ["--direction", "sideways"], []),
    # 3 the CLI refuses itself (its bound, docs/cli.md)
    (dict(threads=0), ["--threads", "0"], [("--threads 0", "threads=0")]),
    (dict(param="nope"), ["--param", "nope"], []),
])
def test_bad_input_raises_the_cli_message_naming_the_argument(args, cli, spellings):
    with pytest.raises(ValueError) as e:
        ss.sweep(ss.Parameters(), **args)
    assert str(e.value) == respelled(cli_error("sweep", *cli), spellings)
