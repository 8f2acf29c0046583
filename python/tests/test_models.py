"""stickslip.models(), stickslip.Model and the model= argument of every function (docs/models.md):
the registry as the CLI lists it, belt_chain with one block equal to the paper's model, a chain's
states by name, re-binding parameters to another model, errors with the CLI's messages, and
parity with the CLI's --model/--model-option on a chain for every command."""
import math
import pickle

import numpy as np
import pytest

import stickslip as ss
from conftest import cli_error, cli_json, respelled, run_cli, without_run_metadata

CHAIN2 = ss.Model("belt_chain", blocks=2)


def model_cli(model):
    """The CLI's --model/--model-option arguments of a Model."""
    args = ["--model", model.name]
    for k, v in model.options.items():
        args += ["--model-option", f"{k}={v}"]
    return args


# The registry ------------------------------------------------------------------------------------

def test_models_lists_every_model_and_friction_law():
    m = ss.models()
    assert [x["name"] for x in m["models"]][:2] == ["belt", "belt_chain"]
    assert [f["name"] for f in m["friction_laws"]] == ["lugre", "lugre_vd", "dahl", "elastoplastic",
                                                      "coulomb"]
    belt = m["models"][0]
    assert [s["name"] for s in belt["states"]] == ["x", "y", "z"]
    assert [p["name"] for p in belt["parameters"]] == list(ss.Parameters.names)
    chain = m["models"][1]
    assert {o["name"] for o in chain["options"]} == {"blocks", "friction", "forcing"}
    assert "kc" in [p["name"] for p in chain["parameters"]]
    # The same dict as `stickslip models --json` (one C++ function for both).
    code, out, err = run_cli("models", "--json")
    assert code == 0, err
    import json
    assert m == json.loads(out)


def test_model_attributes():
    m = ss.Model("belt_chain", blocks=5, friction="lugre")
    assert m.name == "belt_chain" and m.options == {"blocks": 5, "friction": "lugre"}
    assert repr(m) == "Model('belt_chain', blocks=5, friction='lugre')"
    assert m.label == "belt_chain(blocks=5, friction=lugre)"
    assert m.dim == 15 and m.contacts == 5 and len(m.states) == 15
    assert m.states[:3] == [("x_1", "m"), ("y_1", "m/s"), ("z_1", "m")]
    assert m.state_names[-1] == "z_5"
    assert "kc" in m.parameter_names and m.description
    info = {p["name"]: p for p in m.parameter_info}
    assert info["kc"]["unit"] == "N/m" and info["kc"]["range"] == "kc >= 0 N/m"
    assert [o["name"] for o in m.option_info] == ["blocks", "friction", "forcing"]
    # The model's block of every --json summary.
    assert m.to_json()["options"] == {"blocks": "5", "friction": "lugre"}
    # The default model is the paper's.
    d = ss.Model()
    assert d == ss.Model("belt") == ss.Model("belt", friction="lugre") == ss.Parameters().model
    assert repr(d) == "Model('belt', friction='lugre')" and d.dim == 3 and d.contacts == 1


def test_model_equality_hash_pickle_repr():
    a, b = ss.Model("belt_chain", blocks=3), ss.Model("belt_chain", blocks="3", friction="lugre")
    assert a == b and hash(a) == hash(b) and a != ss.Model("belt_chain", blocks=4)
    assert a != ss.Model() and a != "belt_chain"
    assert pickle.loads(pickle.dumps(a)) == a
    assert eval(repr(a), {"Model": ss.Model}) == a
    assert len({a, b, ss.Model()}) == 2


def test_defaults_and_parameters_of_a_model():
    m = ss.Model("belt", friction="lugre_vd")
    p = m.defaults()
    assert p.model == m and "vd" in p.names and p.vd == m.parameter_info[p.names.index("vd")]["default"]
    q = m.parameters(vd=2e-3, sigma2=50)
    assert (q.vd, q.sigma2) == (2e-3, 50) and q == ss.Parameters(model=m, vd=2e-3, sigma2=50)
    assert ss.Parameters(model="belt", sigma2=50) == ss.Parameters(sigma2=50)  # a model by name
    assert ss.Parameters(model="belt_chain").model == ss.Model("belt_chain")
    assert [r["name"] for r in ss.parameter_table(model=CHAIN2)] == list(CHAIN2.parameter_names)


# belt_chain with one block is the paper's model -------------------------------------------------

@pytest.mark.parametrize("sigma2", [50.0, 86.76, 100.0])
def test_one_block_chain_analyze_equals_the_belt(sigma2):
    one = ss.Model("belt_chain", blocks=1)
    a = ss.analyze(ss.Parameters(sigma2=sigma2))
    b = ss.analyze(ss.Parameters(sigma2=sigma2), model=one)
    assert b.params.model == one and b.state_names == ("x_1", "y_1", "z_1")
    np.testing.assert_allclose(b.equilibrium, a.equilibrium, rtol=1e-12, atol=0)
    # Both spectra sorted the same way (decreasing real part), compared relative to their size.
    scale = np.abs(a.eigenvalues).max()
    np.testing.assert_allclose(b.eigenvalues, a.eigenvalues, rtol=1e-12, atol=1e-12 * scale)
    np.testing.assert_allclose(b.coefficients, a.coefficients, rtol=1e-12)
    assert b.stable == a.stable and b.failed_condition == a.failed_condition


def test_one_block_chain_hopf_point_equals_the_belt():
    one = ss.Model("belt_chain", blocks=1)
    a, b = ss.hopf_points(), ss.hopf_points(model=one)
    assert len(a) == len(b) == 1
    assert abs(b.values[0] - a.values[0]) <= 1e-12 * a.values[0]
    assert abs(b.points[0].omega - a.points[0].omega) <= 1e-10 * a.points[0].omega


def test_one_block_chain_simulation_equals_the_belt():
    # The belt integrates with its own fused stages, the chain with the generic ones: the steps
    # differ, so the trajectories agree to the integration tolerance (rtol 1e-8), not to rounding.
    a = ss.simulate(ss.Parameters(sigma2=50), t_end=30, output_step=0.1)
    b = ss.simulate(ss.Parameters(sigma2=50), t_end=30, output_step=0.1,
                    model=ss.Model("belt_chain", blocks=1))
    assert a.attractor == b.attractor == "cycle"
    np.testing.assert_allclose(b.final_state, a.final_state, rtol=1e-8)
    assert b.cycle.period == pytest.approx(a.cycle.period, rel=1e-8)
    assert b.cycle.amplitude == pytest.approx(a.cycle.amplitude, rel=1e-8)
    np.testing.assert_array_equal(b.t, a.t)
    scale = np.abs(a.state).max(axis=0)
    assert (np.abs(b.state - a.state) / scale).max() < 1e-6


# A chain: states by name --------------------------------------------------------------------------

def test_chain_simulation_states_by_name():
    r = ss.simulate(model=CHAIN2, t_end=5)
    n = len(r)
    names = ("x_1", "y_1", "z_1", "x_2", "y_2", "z_2")
    assert r.state_names == names and r.model == CHAIN2
    assert r.state.shape == r.states.shape == (n, 6) and r.t.shape == (n,) and n > 10
    assert r.state.strides == (48, 8) and not r.state.flags.writeable
    for i, name in enumerate(names):
        col = getattr(r, name)
        assert col.shape == (n,) and not col.flags.writeable and not col.flags.owndata
        np.testing.assert_array_equal(col, r.state[:, i])
        np.testing.assert_array_equal(r[name], col)
    assert r.initial_state.shape == r.final_state.shape == r.equilibrium.shape == (6,)
    # Both blocks start from the model's initial state (each the paper's).
    np.testing.assert_array_equal(r.state[0], [0.01, 1.75e-3, 1.1e-5] * 2)
    assert r.events["state"].shape == (len(r.events["t"]), 6)
    with pytest.raises(AttributeError):
        r.x  # the chain has no state x
    with pytest.raises(KeyError, match="its states: x_1"):
        r["q"]
    # Per contact: v_r_i = vb - y_i, the friction force at each sample.
    assert r.v_r.shape == r.friction_force.shape == (n, 2)
    np.testing.assert_allclose(r.v_r, r.params.vb - r.state[:, [1, 4]], rtol=0, atol=1e-18)
    assert r.stick.dtype == np.bool_ and r.stick.shape == (n,)


def test_chain_simulation_matches_the_cli_timeseries(tmp_path):
    r = ss.simulate(model=CHAIN2, t_end=2, initial={"x_2": 0.02})
    code, _, err = run_cli("simulate", *model_cli(CHAIN2), "--t-end", "2", "--initial", "x_2=0.02",
                           "--quiet", "--out", str(tmp_path))
    assert code == 0, err
    with open(tmp_path / "timeseries.csv") as f:
        header = [h.split(" [")[0] for h in f.readline().strip().split(",")]
    rows = np.loadtxt(tmp_path / "timeseries.csv", delimiter=",", skiprows=1, ndmin=2)
    assert header == ["t", *r.state_names, "v_r_1", "friction_force_1", "v_r_2", "friction_force_2",
                      "stick"]
    np.testing.assert_array_equal(rows[:, 0], r.t)
    np.testing.assert_array_equal(rows[:, 1:7], r.state)
    np.testing.assert_array_equal(rows[:, [7, 9]], r.v_r)
    np.testing.assert_array_equal(rows[:, [8, 10]], r.friction_force)
    np.testing.assert_array_equal(rows[:, 11], r.stick)


def test_belt_contact_series():
    r = ss.simulate(ss.Parameters(sigma2=50), t_end=5)
    assert r.v_r.shape == (len(r), 1)
    np.testing.assert_allclose(r.v_r[:, 0], r.params.vb - r.y, rtol=0, atol=1e-18)
    # LuGre: F = sigma0 z + sigma1 dz/dt + sigma2 v_r (docs/model.md); at rest on the belt
    # (first sample: y = vb) dz/dt = 0 and v_r = 0, so F = sigma0 z.
    assert r.friction_force[0, 0] == pytest.approx(r.params.sigma0 * r.z[0], rel=1e-12)


def test_chain_cycle_measures_by_state_name():
    r = ss.simulate(ss.Parameters(sigma2=50), model=CHAIN2, t_end=60, stop_when_converged=True)
    assert r.attractor == "cycle", r
    c = r.cycle
    assert c.state_min.shape == c.state_max.shape == (6,)
    assert c.x_1_min == c.state_min[0] and c.z_2_max == c.state_max[5]
    assert c.amplitude == pytest.approx((c.x_1_max - c.x_1_min) / 2, rel=1e-12)
    assert c.to_json()["x_2_max"] == c.state_max[3]
    with pytest.raises(AttributeError):
        c.x_min


# initial= ------------------------------------------------------------------------------------------

def test_initial_state_forms():
    base = ss.simulate(ss.Parameters(sigma2=50), x0=0.02, y0=0.0, t_end=2)
    by_dict = ss.simulate(ss.Parameters(sigma2=50), initial={"x": 0.02, "y": 0.0}, t_end=2)
    by_text = ss.simulate(ss.Parameters(sigma2=50), initial=["x=0.02", "y=0"], t_end=2)
    full = ss.simulate(ss.Parameters(sigma2=50), initial=base.initial_state, t_end=2)
    for r in (by_dict, by_text, full):
        np.testing.assert_array_equal(r.initial_state, base.initial_state)
        np.testing.assert_array_equal(r.final_state, base.final_state)
    with pytest.raises(ss.InputError, match="initial state has 2 components"):
        ss.simulate(initial=[0.0, 1.0])
    with pytest.raises(TypeError):
        ss.simulate(initial="x=1")


@pytest.mark.parametrize("args,cli,spellings", [
    (dict(initial={"q": 1}), ["--initial", "q=1"], [("--initial:", "initial:")]),
    (dict(initial=["x_2"]), ["--initial", "x_2"],
     [("--initial 'x_2'", "initial='x_2'"), ("e.g. --initial", "e.g. initial")]),
    (dict(x0=0.1), ["--x0", "0.1"], [("--x0:", "x0:")]),
])
def test_chain_initial_errors_are_the_cli_messages_naming_the_argument(args, cli, spellings):
    with pytest.raises(ss.InputError) as e:
        ss.simulate(model=CHAIN2, **args)
    assert str(e.value) == respelled(cli_error("simulate", *model_cli(CHAIN2), *cli), spellings)


# model= re-binding -----------------------------------------------------------------------------

def test_rebinding_carries_shared_values():
    p = ss.Parameters(sigma2=50, vb=2e-3)
    q = ss.analyze(p, model=CHAIN2).params
    assert q.model == CHAIN2 and (q.sigma2, q.vb) == (50, 2e-3)
    assert q.kc == CHAIN2.defaults().kc  # not in the belt: the chain's default
    assert without_run_metadata(ss.analyze(p, model=CHAIN2).to_json()) == \
        without_run_metadata(ss.analyze(q).to_json())
    # Back to the belt: kc is dropped, the shared values stay.
    back = ss.analyze(q.replace(kc=5), model=ss.Model()).params
    assert back == p
    # A model by name; the parameters' own model when model is None; the same model: unchanged.
    assert ss.analyze(p, model="belt_chain").params == q
    assert ss.analyze(q).params.model == CHAIN2
    assert ss.analyze(q, model=ss.Model("belt_chain", blocks=2)).params == q
    # params None: the model's own defaults.
    dahl = ss.Model("belt", friction="dahl")
    assert ss.hopf_points(model=dahl, n=11).params == dahl.defaults()


@pytest.mark.parametrize("call", [
    lambda p, m: ss.analyze(p, model=m).params,
    lambda p, m: ss.hopf_points(p, n=11, model=m).params,
    lambda p, m: ss.eigenvalues(p, n=3, model=m).params,
    lambda p, m: ss.chart(p, nx=3, ny=3, boundaries=False, model=m).params,
    lambda p, m: ss.simulate(p, t_end=0.1, model=m).params,
    lambda p, m: ss.sweep(p, n=2, t_end=0.1, model=m).params,
])
def test_every_function_takes_model(call):
    p = ss.Parameters(sigma2=60)
    q = call(p, CHAIN2)
    assert q.model == CHAIN2 and q.sigma2 == 60
    assert call(p, None) == p


def test_region_map_and_cycles_take_model():
    r = ss.region_map(nx=5, ny=4, model=CHAIN2)
    c = ss.chart(nx=5, ny=4, boundaries=False, model=CHAIN2)
    np.testing.assert_array_equal(r, c.labels)
    assert c.degree == 6 and c.label_name(0) == "stable"
    h = [x for x in ss.hopf_points(model=CHAIN2, n=501).points if x.simple][0]
    b = ss.cycles(param="sigma2", from_hopf=h.value, to=h.value + 0.02, ntst=20, ds=1e-3,
                  model=CHAIN2)
    # The branch's own Hopf search refines on another range: the same point to ~1e-12.
    assert b.params.model == CHAIN2 and b.hopf.value == pytest.approx(h.value, rel=1e-11)
    assert len(b) >= 2
    assert b.multipliers.shape == (len(b), 6) and b.state_max.shape == (len(b), 6)
    np.testing.assert_allclose(b.amplitude, (b.state_max[:, 0] - b.state_min[:, 0]) / 2, rtol=1e-14)


def test_rebinding_errors_are_input_errors():
    # A value carried over must be valid in the new model too (here it is; kc is checked).
    with pytest.raises(ss.InputError) as e:
        ss.Parameters(model=CHAIN2, kc=-1)
    assert str(e.value) == cli_error("analyze", *model_cli(CHAIN2), "--set", "kc=-1")
    with pytest.raises(TypeError):
        ss.analyze(model=3)


# Errors with the CLI's messages -----------------------------------------------------------------

@pytest.mark.parametrize("name,options,cli", [
    ("nope", {}, ["--model", "nope"]),
    ("belt_chain", {"blocks": 0}, ["--model", "belt_chain", "--model-option", "blocks=0"]),
    ("belt_chain", {"blocks": "x"}, ["--model", "belt_chain", "--model-option", "blocks=x"]),
    ("belt", {"blocks": 2}, ["--model", "belt", "--model-option", "blocks=2"]),
    ("belt", {"friction": "stribeck"}, ["--model", "belt", "--model-option", "friction=stribeck"]),
])
def test_bad_models_raise_the_cli_message(name, options, cli):
    with pytest.raises(ss.InputError) as e:
        ss.Model(name, **options)
    assert str(e.value) == cli_error("analyze", *cli)


def test_bad_option_types_and_parameters():
    with pytest.raises(TypeError):
        ss.Model("belt_chain", blocks=True)
    with pytest.raises(TypeError):
        ss.Model("belt", friction=1.5)
    with pytest.raises(ss.InputError) as e:
        ss.Parameters(model=CHAIN2, sigma3=1.0)
    assert str(e.value) == cli_error("analyze", *model_cli(CHAIN2), "--set", "sigma3=1")
    with pytest.raises(ss.InputError) as e:
        ss.Parameters(kc=1.0)  # the belt has no coupling spring
    assert str(e.value) == cli_error("analyze", "--set", "kc=1")
    with pytest.raises(AttributeError, match="kc"):
        ss.Parameters().kc


# Parameters on a model ----------------------------------------------------------------------------

def test_parameters_of_a_chain():
    p = ss.Parameters(model=CHAIN2, kc=5, sigma2=50)
    assert p.kc == 5 and p["kc"] == 5 and p.names == CHAIN2.parameter_names
    assert list(p.as_dict()) == list(CHAIN2.parameter_names)
    assert ss.Parameters.names == ss.Model().parameter_names  # the class: the default model's
    assert "kc" in dir(p)
    q = p.replace(kc=10)
    assert q.model == CHAIN2 and q.kc == 10 and p.kc == 5
    assert p != ss.Parameters(sigma2=50) and p == ss.Parameters(model=CHAIN2, kc=5, sigma2=50)
    assert hash(p) == hash(ss.Parameters(model=CHAIN2, kc=5, sigma2=50))
    assert repr(p).startswith("Parameters(model=Model('belt_chain', blocks=2, friction='lugre'), m=1,")
    assert eval(repr(p), {"Parameters": ss.Parameters, "Model": ss.Model}) == p
    assert pickle.loads(pickle.dumps(p)) == p
    assert math.isclose(ss.Parameters(model=CHAIN2).kc, CHAIN2.defaults().kc)


def test_from_config_with_a_model(tmp_path):
    cfg = tmp_path / "c.toml"
    cfg.write_text('[model]\nname = "belt_chain"\noptions = { blocks = 3 }\n'
                   "[parameters]\nkc = 7\nsigma2 = 60\n")
    p = ss.Parameters.from_config(str(cfg), set=["vb=2e-3"])
    assert p.model == ss.Model("belt_chain", blocks=3) and (p.kc, p.sigma2, p.vb) == (7, 60, 2e-3)
    ref = cli_json("analyze", "--config", str(cfg), "--set", "vb=2e-3")
    assert p.as_dict() == ref["parameters"] and p.model.to_json() == ref["model"]
    # model= wins over the file's [model], as the CLI's --model.
    q = ss.Parameters.from_config(str(cfg), model=CHAIN2)
    assert q.model == CHAIN2 and q.kc == 7
    assert q.as_dict() == cli_json("analyze", "--config", str(cfg), *model_cli(CHAIN2))["parameters"]


# Model's own functions --------------------------------------------------------------------------

def test_model_vector_field_and_jacobian():
    p = CHAIN2.parameters(sigma2=50)
    a = ss.analyze(p)
    f = CHAIN2.rhs(p, a.equilibrium)
    assert f.shape == (6,) and np.abs(f).max() < 1e-9
    np.testing.assert_allclose(CHAIN2.jacobian(p, a.equilibrium), a.jacobian, rtol=1e-14, atol=0)
    np.testing.assert_array_equal(CHAIN2.initial_state(p), [0.01, p.vb, 1.1e-5] * 2)
    with pytest.raises(ss.InputError, match="state has 3 components"):
        CHAIN2.rhs(p, [0.0, 0.0, 0.0])


# Parity with the CLI on a chain, every command -------------------------------------------------

def test_chain_parity_analyze_hopf_eigen():
    cli = model_cli(CHAIN2)
    p = ss.Parameters(sigma2=50)
    assert without_run_metadata(ss.analyze(p, model=CHAIN2).to_json()) == \
        without_run_metadata(cli_json("analyze", *cli, "--set", "sigma2=50"))
    assert without_run_metadata(ss.hopf_points(model=CHAIN2, n=501).to_json()) == \
        without_run_metadata(cli_json("hopf", *cli, "--n", "501"))
    assert without_run_metadata(ss.eigenvalues(model=CHAIN2, n=41).to_json()) == \
        without_run_metadata(cli_json("eigen", *cli, "--n", "41"))


def test_chain_parity_chart_simulate_sweep():
    cli = model_cli(CHAIN2)
    assert without_run_metadata(ss.chart(model=CHAIN2, nx=11, ny=7).to_json()) == \
        without_run_metadata(cli_json("chart", *cli, "--nx", "11", "--ny", "7"))
    assert without_run_metadata(ss.simulate(model=CHAIN2, t_end=5, sections=["x_2:0.01:+1"]).to_json()) == \
        without_run_metadata(cli_json("simulate", *cli, "--t-end", "5", "--section", "x_2:0.01:+1"))
    assert without_run_metadata(ss.sweep(model=CHAIN2, start=60, stop=100, n=2, t_end=10).to_json()) == \
        without_run_metadata(cli_json("sweep", *cli, "--from", "60", "--to", "100", "--n", "2",
                                      "--t-end", "10"))


def test_chain_parity_cycles():
    h = [x for x in ss.hopf_points(model=CHAIN2).points if x.simple][0]
    py = ss.cycles(param="sigma2", from_hopf=86.76, to=86.8, ntst=20, ds=1e-3, model=CHAIN2)
    assert py.hopf.value == pytest.approx(h.value, rel=1e-11)
    cli = cli_json("cycles", *model_cli(CHAIN2), "--from-hopf", "86.76", "--to", "86.8", "--ntst",
                   "20", "--ds", "1e-3")
    py, cli = without_run_metadata(py.to_json()), without_run_metadata(cli)
    py["counters"].pop("seconds")
    cli["counters"].pop("seconds")
    assert py == cli


def test_friction_laws_run_through_every_analysis():
    for law in ("lugre", "lugre_vd", "dahl", "elastoplastic"):
        m = ss.Model("belt", friction=law)
        a = ss.analyze(model=m)
        assert a.equilibrium.shape == (m.dim,) and a.params.model == m
        r = ss.simulate(model=m, t_end=1)
        assert r.state.shape[1] == m.dim and r.status in ("success", "stopped")
        assert ss.Parameters(model=m).model.options["friction"] == law
