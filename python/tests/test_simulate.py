"""stickslip.simulate: attractors at the paper's S1 and S3, strided views, exceptions, parity with
the CLI's `simulate --json`."""
import numpy as np
import pytest

import stickslip as ss
from conftest import cli_error, cli_json, respelled, run_cli, without_run_metadata

S1 = ss.Parameters(sigma2=100)  # paper Sec. 4.2: right of S2 = 86.76, the equilibrium is stable
S3 = ss.Parameters(sigma2=50)   # left of S2: unstable equilibrium, stick-slip cycle (paper Fig. 7)


def test_s1_settles_on_the_analytic_equilibrium():
    r = ss.simulate(S1, t_end=60, stop_when_converged=True)
    assert r.attractor == "equilibrium" and r.status in ("success", "stopped")
    # Oracle: the closed-form equilibrium of analyze() (docs/model.md Eq. 5), not the integrator.
    eq = ss.analyze(S1).equilibrium
    np.testing.assert_allclose(r.equilibrium, eq, rtol=1e-12)
    np.testing.assert_allclose(r.final_state, eq, rtol=1e-4, atol=1e-8)  # y decays to 0: absolute
    assert r.cycle is None


def test_s3_ends_on_a_stick_slip_cycle():
    r = ss.simulate(S3, t_end=60, stop_when_converged=True)
    assert r.attractor == "cycle", r
    c = r.cycle
    # Stick-slip: during sticking the mass moves with the belt, so v_r = vb - y reaches ~0 and
    # y never exceeds vb by more than the integration tolerance (docs/model.md, LuGre: sticking).
    assert abs(c.min_vr) < 5e-2 * S3.vb and c.stick_fraction > 0
    assert c.period > 0 and c.amplitude > 0 and c.switchings >= 2
    # The samples over the last period span the reported extremes of x.
    last = r.t >= r.t_final - c.period
    assert r.x[last].max() <= c.x_max * (1 + 1e-6) and r.x[last].min() >= c.x_min * (1 - 1e-6) - 1e-9


def test_strided_views_of_the_samples():
    r = ss.simulate(S3, t_end=5)
    n = len(r)
    assert r.t.shape == (n,) and r.state.shape == (n, 3) and n > 10
    for a in (r.t, r.state, r.x, r.y, r.z, r.final_state, r.initial_state):
        assert a.dtype == np.float64 and not a.flags.writeable
    # No copy: the samples are one row of 3 doubles each (24 bytes), the times a separate array.
    assert r.state.strides == (24, 8) and r.t.strides == (8,) and r.x.strides == (24,)
    assert r.state.flags.c_contiguous and r.states.shape == r.state.shape
    np.testing.assert_array_equal(r.state[:, 0], r.x)
    np.testing.assert_array_equal(r.state[:, 2], r.z)
    assert r.t[0] == 0.0 and np.all(np.diff(r.t) > 0) and r.t[-1] == r.t_final == 5.0
    # The paper's initial state (x0 = 0.01 m, y0 = vb, z0 = 1.1e-5 m; Figs. 5-7).
    np.testing.assert_array_equal(r.state[0], [0.01, S3.vb, 1.1e-5])
    np.testing.assert_array_equal(r.state[-1], r.final_state)
    assert isinstance(r.stats, dict) and r.stats["steps"] > 0


def test_uniform_output_and_views_outlive_the_result():
    x = ss.simulate(S3, t_end=2, output_step=0.25, x0=0.02, y0=0.0, z0=0.0).state
    assert x.shape == (9, 3)
    np.testing.assert_array_equal(x[0], [0.02, 0.0, 0.0])
    # The view keeps the result alive (its base), so it stays valid after the result is gone.
    import gc
    gc.collect()
    assert np.isfinite(x).all()


@pytest.mark.parametrize("params,cli", [(S1, ["--set", "sigma2=100"]), (S3, ["--set", "sigma2=50"])])
def test_parity_with_cli(params, cli):
    py = ss.simulate(params, t_end=10).to_json()
    assert without_run_metadata(py) == without_run_metadata(cli_json("simulate", *cli, "--t-end", "10"))


def test_parity_with_cli_options():
    py = ss.simulate(S3, x0=0.012, t_end=8, rtol=1e-6, method="implicit", output_step=0.5,
                     stop_when_converged=True).to_json()
    cli = cli_json("simulate", "--set", "sigma2=50", "--x0", "0.012", "--t-end", "8", "--rtol",
                   "1e-6", "--method", "implicit", "--output-step", "0.5", "--stop-when-converged")
    assert without_run_metadata(py) == without_run_metadata(cli)
    assert py["series_rows"] == 17


@pytest.mark.parametrize("args,cli,spellings", [
    (dict(t_end=-1), ["--t-end=-1"], [("--t-end -1", "t_end=-1")]),
    (dict(rtol=1.0), ["--rtol", "1"], [("--rtol 1", "rtol=1")]),
    (dict(method="rk4"), ["--method", "rk4"], []),
    (dict(output_step=1e-6), ["--output-step", "1e-6"],
     [("--output-step 1e-06", "output_step=1e-06"), ("--max-rows", "max_rows")]),
    (dict(max_steps=0), ["--max-steps", "0"], [("--max-steps 0", "max_steps=0")]),
    (dict(sections=["q:0:+1"]), ["--section", "q:0:+1"], [("--section 'q:0:+1'", "sections='q:0:+1'")]),
])
def test_bad_input_raises_the_cli_message_naming_the_argument(args, cli, spellings):
    with pytest.raises(ValueError) as e:
        ss.simulate(ss.Parameters(), **args)
    assert str(e.value) == respelled(cli_error("simulate", *cli), spellings)


def test_threaded_calls_match_sequential():
    import concurrent.futures as cf
    runs = [dict(params=S3, t_end=5), dict(params=S1, t_end=5), dict(params=S3, x0=0.02, t_end=5)]
    sequential = [ss.simulate(**k).to_json()["final_state"] for k in runs]
    with cf.ThreadPoolExecutor(max_workers=2) as pool:
        futures = [pool.submit(ss.simulate, **k) for k in runs]
        threaded = [f.result(timeout=60).to_json()["final_state"] for f in futures]
    assert threaded == sequential


def test_user_sections_match_the_cli_events_csv(tmp_path):
    # Section y = 0 downward on S3: once per stick-slip period, so the last two such events are
    # one cycle period apart (the period from the x = x_e returns: an independent measure).
    r = ss.simulate(S3, t_end=40, sections=["y:0:-1"])
    assert r.attractor == "cycle"
    ev = r.events
    n = len(ev["t"])
    assert ev["state"].shape == (n, 3) and ev["kind"].dtype == np.int8
    user = ev["kind"] == 2
    assert (ev["section"][user] == 0).all() and (ev["direction"][user] == -1).all()
    assert (ev["section"][~user] == -1).all()
    np.testing.assert_allclose(ev["state"][user][:, 1], 0.0, atol=1e-12)
    t = ev["t"][user]
    assert len(t) >= 3 and abs(t[-1] - t[-2] - r.cycle.period) < 1e-6
    # The CLI's events.csv row for row.
    code, _, err = run_cli("simulate", "--set", "sigma2=50", "--t-end", "40", "--section", "y:0:-1",
                           "--quiet", "--out", str(tmp_path))
    assert code == 0, err
    rows = np.loadtxt(tmp_path / "events.csv", delimiter=",", skiprows=1, ndmin=2)
    assert rows.shape == (n, 7)
    np.testing.assert_array_equal(rows[:, 0], ev["t"])
    np.testing.assert_array_equal(rows[:, 1], ev["kind"])
    np.testing.assert_array_equal(rows[:, 2], ev["section"])
    np.testing.assert_array_equal(rows[:, 4:], ev["state"])
