"""stickslip.cycles: the branch from the paper's Hopf point S2, a short way (to sigma2 = 86.85, the
side where the subcritical branch lives; coarse mesh so that it is fast), first_lyapunov and
criticality, exceptions, parity with the CLI's `cycles --json`."""
import numpy as np
import pytest

import stickslip as ss
from conftest import cli_error, cli_json, respelled, without_run_metadata

S2 = 86.76  # paper Sec. 4.2: Hopf point in sigma2 at vb = 1.75e-3


def short_branch():
    return ss.cycles(ss.Parameters(), "sigma2", from_hopf=S2, to=86.85, ntst=20, ds=1e-3)


def without_timing(summary):
    s = without_run_metadata(summary)
    s["counters"].pop("seconds")
    return s


def test_branch_starts_at_the_hopf_point():
    b = short_branch()
    assert b.status == "reached_end" and len(b) >= 3, b
    h = b.hopf
    assert abs(h.value - S2) < 5e-3 and b.param_name == "sigma2"
    n = len(b)
    for a, dt in ((b.param, np.float64), (b.period, np.float64), (b.amplitude, np.float64),
                  (b.min_vr, np.float64), (b.stable, np.bool_)):
        assert a.shape == (n,) and a.dtype == dt and not a.flags.writeable
    assert b.multipliers.shape == (n, 3) and b.multipliers.dtype == np.complex128
    assert b.param[-1] == 86.85
    # Hopf theorem: the period tends to 2 pi / omega at the Hopf point (omega from hopf_points,
    # a different computation: eigenvalues of the Jacobian), and the amplitude grows like
    # sqrt(|mu - mu_H|), so amplitude^2 / |mu - mu_H| tends to a constant.
    # With ds = 1e-3 the first cycle is 5.5e-4 from the Hopf point and its period 6e-4 relative
    # longer (the period grows about linearly in mu - mu_H, at 0.82 s per unit sigma2).
    assert abs(b.period[0] - 2 * np.pi / h.omega) < 2e-3 * b.period[0]
    near = np.abs(b.param - h.value) < 5e-3  # the square-root law holds close to mu_H only
    assert near.sum() >= 3
    ratio = b.amplitude[near] ** 2 / np.abs(b.param[near] - h.value)
    assert abs(ratio[-1] / ratio[0] - 1) < 0.05, ratio
    # One multiplier of a cycle is 1 (the flow direction).
    assert np.min(np.abs(b.multipliers - 1), axis=1).max() < 1e-3


def test_criticality_matches_the_branch():
    b = short_branch()
    h = b.hopf
    assert np.isfinite(h.first_lyapunov) and h.criticality in ("supercritical", "subcritical")
    assert h.criticality == ("supercritical" if h.first_lyapunov < 0 else "subcritical")
    # Supercritical: stable small cycles; subcritical: unstable ones (Kuznetsov Thm. 3.3).
    assert bool(b.stable[1]) == (h.criticality == "supercritical")
    assert h.to_json()["criticality"] == h.criticality


def test_parity_with_cli():
    py = short_branch().to_json()
    cli = cli_json("cycles", "--from-hopf", "86.76", "--to", "86.85", "--ntst", "20",
                   "--ds", "1e-3")
    assert without_timing(py) == without_timing(cli)
    assert py["special_points"] == short_branch().special_points


@pytest.mark.parametrize("args,cli,spellings", [
    (dict(from_hopf=10, to=20), ["--from-hopf", "10", "--to", "20"], [("--from-hopf 10", "from_hopf 10")]),
    (dict(param="nope", from_hopf=S2, to=86), ["--param", "nope", "--from-hopf", "86.76", "--to", "86"], []),
    (dict(from_hopf=S2, to=86, ntst=1), ["--from-hopf", "86.76", "--to", "86", "--ntst", "1"],
     [("--ntst 1", "ntst=1")]),
    (dict(from_hopf=S2, to=86, ds=1), ["--from-hopf", "86.76", "--to", "86", "--ds", "1"],
     [("--ds 1", "ds=1"), ("--ds-min", "ds_min"), ("--ds-max", "ds_max")]),
])
def test_bad_input_raises_the_cli_message_naming_the_argument(args, cli, spellings):
    with pytest.raises(ValueError) as e:
        ss.cycles(ss.Parameters(), **args)
    assert str(e.value) == respelled(cli_error("cycles", *cli), spellings)


def test_to_is_required_and_the_branch_needs_one_start():
    with pytest.raises(TypeError, match=r"cycles\(\) missing required argument 'to'"):
        ss.cycles(from_hopf=S2)
    with pytest.raises(ss.InputError, match=r"^to must be a finite number$"):
        ss.cycles(from_hopf=S2, to=float("nan"))
    with pytest.raises(ss.InputError,
                       match=r"^from_hopf is required \(or from_simulation\): where the branch starts$"):
        ss.cycles(to=86)
    with pytest.raises(ss.InputError, match=r"^from_hopf=86.76 and from_simulation are two starts"):
        ss.cycles(from_hopf=S2, from_simulation=True, to=86)


def test_branch_from_a_simulated_stick_slip_cycle():
    # The stable stick-slip cycle at sigma2 = 50 (docs/periodic.md: the event-located simulation's
    # period 2.754838088669713 at rtol 1e-12), reached from the paper's initial state.
    p = ss.Parameters(sigma2=50)
    b = ss.cycles(p, "sigma2", from_simulation=True, to=49, ntst=100, error_estimate=False)
    assert b.status == "reached_end", b
    assert b.hopf is None and b.start["kind"] == "simulation"
    assert b.param[0] == 50.0 and b.param[-1] == 49.0
    assert abs(b.period[0] - 2.754838088669713) < 1e-9
    assert abs(b.start["period"] - 2.754838088669713) < 1e-5
    assert "simulated cycle at sigma2 = 50" in repr(b)


def test_error_estimates_per_point():
    # Each point re-solved on the halved mesh (docs/periodic.md): finite, non-negative estimates,
    # and the short smooth branch (no crossing of v_r = 0 yet) is known to far better than 1e-6.
    b = short_branch()
    assert b.period_error.shape == b.period.shape
    assert np.all(np.isfinite(b.period_error)) and np.all(b.period_error >= 0)
    assert np.all(np.isfinite(b.amplitude_error)) and np.all(np.isfinite(b.min_vr_error))
    assert np.max(b.period_error / b.period) < 1e-6
    off = ss.cycles(ss.Parameters(), "sigma2", from_hopf=S2, to=86.85, ntst=20, ds=1e-3,
                    error_estimate=False)
    assert np.all(np.isnan(off.period_error))
    np.testing.assert_array_equal(off.period, b.period)  # the estimate leaves the branch alone


def test_the_branch_past_grazing_has_the_simulations_period():
    # The crossings of v_r = 0 as segment ends: the period at sigma2 = 50 is the event-located
    # simulation's, 2.754838088669713 s (tests/test_cycle_convergence.cpp), to 1e-10.
    b = ss.cycles(ss.Parameters(), "sigma2", from_hopf=86.76, to=50)
    assert b.param[-1] == 50.0
    assert abs(b.period[-1] / 2.754838088669713 - 1) < 1e-10


def test_hybrid_stick_slip_branch_has_segments_and_exact_zero_multipliers():
    # friction=coulomb with vs = 0 (constant kinetic level Fc = 1 below Fs = 1.5), sigma2 = 0: the
    # closed-form stick-slip cycle of the Coulomb block, T = (pi + 2 atan2(vb / w, (Fs - Fc) / k)) / w
    # + 2 (Fs - Fc) / (k vb), w = sqrt(k / m) = 10 rad/s (tests/test_hybrid_cycles.cpp derives it).
    model = ss.Model("belt", friction="coulomb")
    p = model.defaults().replace(vs=0.0, sigma2=0.0, vb=0.01)
    b = ss.cycles(p, "vb", from_simulation=True, x0=0.02, to=0.02)
    assert b.status == "reached_end", b
    w, dx = 10.0, 0.5 / 100.0
    exact = (np.pi + 2 * np.arctan2(b.param / w, dx)) / w + 2 * dx / b.param
    np.testing.assert_allclose(b.period, exact, rtol=0, atol=1e-10)
    assert len(b.segments) == len(b)
    for segs, zeros, mult, period in zip(b.segments, b.zero_multipliers, b.multipliers, b.period):
        assert sorted(s["modes"][0] for s in segs) == ["slip+", "stick"]
        assert abs(sum(s["duration"] for s in segs) - period) < 1e-12
        assert zeros == 1 and mult[1] == 0
