"""stickslip.Parameters: keyword construction, defaults, validation with the CLI's messages,
replace, as_dict, repr, pickling, config files."""
import math
import os
import pickle

import pytest

import stickslip as ss
from conftest import cli_error, cli_json

NAMES = ("m", "k", "sigma0", "sigma1", "sigma2", "Fc", "Fs", "vs", "vb", "delta")


def test_defaults_are_table1():
    # Paper Table 1 (docs/model.md), sigma1 = sqrt(1e5) (the extracted table lost the root),
    # vb = 1.75e-3 m/s (the paper's Hopf study), delta = 1.
    p = ss.Parameters()
    assert p.as_dict() == {"m": 1.0, "k": 100.0, "sigma0": 1e5, "sigma1": math.sqrt(1e5),
                           "sigma2": 0.4, "Fc": 1.0, "Fs": 1.5, "vs": 1e-3, "vb": 1.75e-3,
                           "delta": 1.0}
    assert ss.Parameters.names == NAMES
    assert [row["name"] for row in ss.parameter_table()] == list(NAMES)


def test_defaults_match_cli():
    assert ss.Parameters().as_dict() == cli_json("analyze")["parameters"]


def test_keywords_attributes_and_aliases():
    p = ss.Parameters(sigma2=86.76, vb=2e-3)
    assert p.sigma2 == 86.76 and p["vb"] == 2e-3 and p.m == 1.0
    # The CLI's aliases (parameters.cpp) are accepted as keywords too.
    assert ss.Parameters(v_belt=3e-3).vb == 3e-3
    # numpy scalars are real numbers too (a sweep over np.linspace passes them).
    import numpy as np
    assert ss.Parameters(sigma2=np.float64(2.5), k=np.int64(50)).as_dict()["k"] == 50.0
    with pytest.raises(ValueError, match="given twice"):
        ss.Parameters(vb=1e-3, v_belt=2e-3)
    with pytest.raises(TypeError):
        ss.Parameters(sigma2="50")
    with pytest.raises(TypeError):
        ss.Parameters(1.0)  # keywords only


def test_replace_returns_a_validated_copy():
    p = ss.Parameters(sigma2=50)
    q = p.replace(sigma2=100, Fs=2.0)
    assert (p.sigma2, p.Fs) == (50, 1.5) and (q.sigma2, q.Fs) == (100, 2.0)
    with pytest.raises(ss.InputError):
        p.replace(Fs=0.5)  # Fs < Fc


@pytest.mark.parametrize("name,value", [("sigma2", -1), ("m", 0), ("Fs", 0.5), ("delta", 0),
                                        ("vs", float("nan")), ("k", float("inf"))])
def test_invalid_values_raise_the_cli_message(name, value):
    with pytest.raises(ValueError) as e:
        ss.Parameters(**{name: value})
    assert isinstance(e.value, ss.InputError)
    assert str(e.value) == cli_error("analyze", "--set", f"{name}={value}")


def test_unknown_name_raises_the_cli_message():
    with pytest.raises(ValueError) as e:
        ss.Parameters(sigma3=1.0)
    assert str(e.value) == cli_error("analyze", "--set", "sigma3=1")


def test_repr_round_trips():
    p = ss.Parameters(sigma2=86.76, vb=1.75e-3, delta=2)
    text = repr(p)
    assert text.startswith("Parameters(m=1, k=100, sigma0=100000, ")
    assert eval(text, {"Parameters": ss.Parameters}) == p


def test_equality_hash_pickle():
    p = ss.Parameters(sigma2=3.0)
    assert p == ss.Parameters(sigma2=3.0) and p != ss.Parameters()
    assert hash(p) == hash(ss.Parameters(sigma2=3.0))
    assert pickle.loads(pickle.dumps(p)) == p


def test_from_config_is_the_cli_resolution(tmp_path):
    cfg = tmp_path / "c.toml"
    cfg.write_text("[parameters]\nsigma2 = 86.76\nvb = 2e-3\n")
    p = ss.Parameters.from_config(str(cfg), set=["Fs=2"])
    assert p.as_dict() == cli_json("analyze", "--config", str(cfg), "--set", "Fs=2")["parameters"]
    bad = tmp_path / "bad.toml"
    bad.write_text("[parameters]\nsigma2 = -4\n")
    with pytest.raises(ValueError) as e:
        ss.Parameters.from_config(str(bad))
    assert str(e.value) == cli_error("analyze", "--config", str(bad))


def test_table1_config_is_the_defaults():
    # configs/table1.toml writes out paper Table 1; it must equal the built-in defaults.
    src = os.environ.get("STICKSLIP_SOURCE_DIR")
    if not src:
        pytest.skip("STICKSLIP_SOURCE_DIR not set")
    p = ss.Parameters.from_config(os.path.join(src, "configs", "table1.toml"))
    assert p == ss.Parameters()
    g = ss.Parameters.from_config(os.path.join(src, "configs", "gaussian_stribeck.toml"))
    assert g == ss.Parameters(delta=2)
    s = ss.Parameters.from_config(os.path.join(src, "configs", "stiff_bristles.toml"))
    assert s == ss.Parameters(sigma0=1e8, sigma1=1e4)
