"""stickslip.Model.from_file and Model.from_string (docs/model_files.md): the paper's model as a
file gives the built-in model's Hopf point, a string round trip gives the file's, and a mistake
raises InputError with FILE:LINE:COLUMN."""
import os

import pytest

import stickslip as ss

HERE = os.path.dirname(os.path.abspath(__file__))
PAPER = os.path.join(HERE, "..", "..", "configs", "models", "belt_lugre.toml")


def test_from_file_gives_the_built_in_hopf_point():
    m = ss.Model.from_file(PAPER)
    assert m.name == "belt_lugre_file"
    built_in = ss.hopf_points(ss.Parameters(), "sigma2", 0, 200, n=2001).points[0]
    ours = ss.hopf_points(ss.Parameters(model=m), "sigma2", 0, 200, n=2001).points[0]
    assert ours.value == pytest.approx(built_in.value, rel=1e-10)
    assert ours.omega == pytest.approx(built_in.omega, rel=1e-10)


def test_from_string_round_trip():
    with open(PAPER) as f:
        text = f.read()
    a = ss.Model.from_string(text)
    b = ss.Model.from_file(PAPER)
    assert a.name == b.name
    ha = ss.hopf_points(ss.Parameters(model=a), "sigma2", 0, 200, n=201).points[0].value
    hb = ss.hopf_points(ss.Parameters(model=b), "sigma2", 0, 200, n=201).points[0].value
    assert ha == hb


def test_errors_are_input_errors_with_file_line_column():
    text = '[model]\nname = "t"\nstates = ["x"]\n[model.equations]\nx = "-kk*x"\n'
    with pytest.raises(ss.InputError) as e:
        ss.Model.from_string(text, "mine.toml")
    assert str(e.value) == "mine.toml:5:7: unknown name 'kk' in the equation of x (names: x, pi)"


def test_compiled_backend_gives_the_interpreters_hopf_point():
    # The compiled backend (models/compiled_model.hpp): the same Hopf point as the built-in model
    # to 1e-10, and the backend in the model's options (every output's metadata).
    m = ss.Model.from_file(PAPER, backend="compiled")
    built_in = ss.hopf_points(ss.Parameters(), "sigma2", 0, 200, n=2001).points[0]
    ours = ss.hopf_points(ss.Parameters(model=m), "sigma2", 0, 200, n=2001).points[0]
    assert ours.value == pytest.approx(built_in.value, rel=1e-10)
    assert ours.first_lyapunov == pytest.approx(built_in.first_lyapunov, rel=1e-10)
    assert dict(m.options)["backend"] == "compiled"
    with pytest.raises(ss.InputError, match=r"backend = 'jit' \(allowed: interpreter, compiled\)"):
        ss.Model.from_file(PAPER, backend="jit")


def test_messages_with_non_ascii_and_invalid_utf8_reach_python_whole():
    # A character that is not ASCII is quoted whole, with its code point (cut to one byte, the
    # message would not be UTF-8 and would reach Python empty).
    text = '[model]\nname = "t"\nstates = ["x"]\n[model.equations]\nx = "-x*\u00b5"\n'
    with pytest.raises(ss.InputError) as e:
        ss.Model.from_string(text, "mine.toml")
    assert str(e.value) == "mine.toml:5:9: syntax error in \"-x*\u00b5\": expected operand, found '\u00b5' (U+00B5)"
    # A message that is not UTF-8 (an origin given as bytes) arrives with the byte escaped.
    with pytest.raises(ss.InputError) as e:
        ss.Model.from_string('[model]\nname = "t"\nstates = ["x"]\n[model.equations]\nx = "-kk*x"\n',
                             b"mine\xff.toml")
    assert str(e.value) == "mine\\xff.toml:5:7: unknown name 'kk' in the equation of x (names: x, pi)"
