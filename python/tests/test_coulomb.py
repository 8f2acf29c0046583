"""friction="coulomb" (set-valued Coulomb friction that sticks) through stickslip.Model: the
closed-form stick-slip cycle of the block with constant kinetic friction (tests/test_coulomb.cpp
derives it: t_stick = 2 (Fs - Fc) / (k vb), t_slip = (2 pi - 2 atan2(w (Fs - Fc) / k, vb)) / w),
the modes and transitions of a Simulation, the stick column from the modes, the sliding
equilibrium's analyses, a small basin and the CLI's parity."""
import math

import numpy as np
import pytest

import stickslip as ss
from conftest import cli_json

COULOMB = ss.Model("belt", friction="coulomb")


def closed_form_period(p):
    w = math.sqrt(p["k"] / p["m"])
    xi0 = (p["Fs"] - p["Fc"]) / p["k"]
    t_slip = (2 * math.pi - 2 * math.atan2(w * xi0, p["vb"])) / w
    t_stick = 2 * (p["Fs"] - p["Fc"]) / (p["k"] * p["vb"])
    return t_slip, t_stick


def test_coulomb_is_a_friction_law_with_two_states():
    laws = {f["name"]: f for f in ss.models()["friction_laws"]}
    assert "coulomb" in laws
    assert [q["name"] for q in laws["coulomb"]["parameters"]] == ["sigma2", "Fc", "Fs", "vs", "delta"]
    p = COULOMB.defaults()
    assert list(p.names) == ["m", "k", "sigma2", "Fc", "Fs", "vs", "vb", "delta"]


def test_closed_form_cycle_modes_and_transitions():
    p = COULOMB.defaults().replace(vs=0.0, sigma2=0.0)
    t_slip, t_stick = closed_form_period(p)
    s = ss.simulate(p, t_end=40.0, rtol=1e-10, cycle_tol=1e-9)
    assert s.attractor == "cycle", s.message
    assert s.cycle.period == pytest.approx(t_slip + t_stick, rel=1e-10)
    assert s.cycle.stick_fraction == pytest.approx(t_stick / (t_slip + t_stick), rel=1e-9)
    tr = s.transitions
    assert list(tr["contact"][:4]) == [1, 1, 1, 1]
    assert list(tr["from"][:4]) == [0, 1, 0, 1] and list(tr["to"][:4]) == [1, 0, 1, 0]
    assert tr["t"][1] - tr["t"][0] == pytest.approx(t_slip, rel=1e-10)
    assert tr["t"][2] - tr["t"][1] == pytest.approx(t_stick, rel=1e-10)
    # The stick column is the modes' (a stuck sample has v_r = 0 exactly: y = vb).
    modes = s.modes
    assert modes.shape == (len(s), 1)
    assert np.array_equal(s.stick, modes[:, 0] == 0)
    assert np.all(s.v_r[modes[:, 0] == 0] == 0.0)
    # A stuck contact's force is its required force k x.
    stuck = modes[:, 0] == 0
    assert np.allclose(s.friction_force[stuck, 0], p["k"] * s.x[stuck], rtol=0, atol=1e-14)
    assert s.to_json()["final_modes"][0] in ("stick", "slip+")


def test_sliding_equilibrium_and_its_hopf_point():
    p = COULOMB.defaults()
    expected = (p["Fs"] - p["Fc"]) / p["vs"] * math.exp(-p["vb"] / p["vs"])
    h = ss.hopf_points(p, "sigma2", 0, 200)
    assert len(h.points) == 1
    assert h.points[0].value == pytest.approx(expected, rel=1e-10)


def test_basin_runs_on_the_modes():
    # S3 (sigma2 = 50): the sliding equilibrium is unstable, every sample ends on the stick-slip
    # cycle, with the stick fraction of the modes.
    p = COULOMB.defaults().replace(sigma2=50.0)
    b = ss.basin(p, samples=16, t_end=100, seed=3, box={"x": (0.005, 0.015), "y": (-0.01, 0.01)})
    point = b["points"][0]
    assert point["undecided"] == 0
    assert [a["kind"] for a in point["attractors"]] == ["cycle"]
    assert np.all(b["kind"] == 1)
    assert np.all((b["stick_fraction"] > 0.3) & (b["stick_fraction"] < 1))


def test_cli_parity():
    p = COULOMB.defaults().replace(vs=0.0, sigma2=0.0)
    s = ss.simulate(p, t_end=20.0)
    j = cli_json("simulate", "--model-option", "friction=coulomb", "--set", "vs=0", "--set",
                 "sigma2=0", "--t-end", "20")
    assert j["cycle"]["period"] == s.cycle.period
    assert j["transitions"] == s.stats["transitions"]
