"""The functions bound from the library's requests: their keyword arguments are the request's
fields (stickslip.request_fields(), the table the module exports), their --help options are
the same fields, and bad calls name the argument."""
import inspect
import re

import pytest

import stickslip as ss
from conftest import run_cli

TABLES = {t["command"]: t for t in ss.request_fields()}


def python_names(table):
    fields = [f for f in table["fields"] if f["keyword"] is not None]
    return (["params"] + [f["keyword"] for f in fields if not f["keyword_only"]]
            + [f["keyword"] for f in fields if f["keyword_only"]] + ["model"])


def test_the_commands_on_requests():
    assert set(TABLES) == {"analyze", "hopf", "hopf-curve", "chart", "eigen", "simulate", "sweep",
                           "cycles", "cycle-curve", "basin", "map"}


# The fields that one front end takes alone (requests/basin.hpp says why): the CLI's checkpoint,
# MPI job and figures, basin's figure plane, and basin's initial states as a file on the command
# line and as an array here. Every other field is an option and an argument both.
ONE_FRONT_END = {
    "basin": {"cli": {"initial_states_file", "checkpoint", "resume", "plane", "no_figures"},
              "python": {"initial_states"}},
    "map": {"cli": {"checkpoint", "resume", "no_figures"}, "python": set()},
    "cycles": {"cli": {"no_figures"}, "python": set()},
    "cycle-curve": {"cli": {"no_figures"}, "python": set()},
    "chart": {"cli": {"cycles", "cycles_ntst", "map_dir"}, "python": set()},
}


@pytest.mark.parametrize("command", sorted(TABLES))
def test_only_the_listed_fields_belong_to_one_front_end(command):
    fields = TABLES[command]["fields"]
    expected = ONE_FRONT_END.get(command, {"cli": set(), "python": set()})
    assert {f["name"] for f in fields if f["keyword"] is None} == expected["cli"]
    assert {f["name"] for f in fields if f["flag"] is None} == expected["python"]


@pytest.mark.parametrize("command", sorted(TABLES))
def test_keyword_arguments_are_the_requests_fields(command):
    table = TABLES[command]
    sig = inspect.signature(getattr(ss, table["function"]))
    assert list(sig.parameters) == python_names(table)
    keyword_only = {f["keyword"] for f in table["fields"] if f["keyword_only"]} | {"model"}
    for name, p in sig.parameters.items():
        assert (p.kind == p.KEYWORD_ONLY) == (name in keyword_only), name
    required = {f["keyword"] for f in table["fields"] if f["required"]}
    assert {n for n, p in sig.parameters.items() if p.default is p.empty} == required
    # The docstring's numpy-style Parameters section has each argument with its meaning.
    doc = getattr(ss, table["function"]).__doc__
    assert "\nParameters\n----------\nparams : Parameters, optional\n" in doc
    assert "\nmodel : Model or str, optional\n" in doc and "\nRaises\n------\nInputError\n" in doc
    for f in table["fields"]:
        if f["keyword"] is not None:
            assert re.search(rf"\n{f['keyword']} : (required|default [^\n]+)\n    {re.escape(f['meaning'])}", doc), f

            assert "`" not in f["meaning"] and "--" not in f["meaning"], f["name"]


@pytest.mark.parametrize("command", sorted(TABLES))
def test_cli_options_are_the_requests_fields(command):
    code, out, err = run_cli(command, "--help")
    assert code == 0, err
    common = {"--help", "--model", "--model-option", "--config", "--set", "--out", "--json", "--quiet"}
    options = set(re.findall(r"^\s+(?:-\w, )?(--[a-z0-9-]+)", out, re.M)) - common
    flags = set()
    for f in TABLES[command]["fields"]:
        flags |= {f["flag"], f["flag_second"]} - {None}
    assert options == flags


def test_a_bad_call_names_the_argument():
    with pytest.raises(TypeError, match=r"simulate\(\) got an unexpected keyword argument 'rtoll'"):
        ss.simulate(rtoll=1e-6)
    with pytest.raises(TypeError, match=r"simulate\(\): rtol must be a number, not str"):
        ss.simulate(rtol="tight")
    with pytest.raises(TypeError, match=r"sweep\(\) got multiple values for argument 'param'"):
        ss.sweep(None, "vb", param="vb")
    with pytest.raises(ss.InputError, match=r"^rtol=1 is out of range \(allowed: 1e-14 <= rtol <= 1e-2\)$"):
        ss.simulate(rtol=1)
