"""stickslip.basin and stickslip.map (docs/basin.md): the same results as the CLI's
`stickslip basin` and `stickslip map` (the same plan and chunks), for any thread count, and the
fractions with their binomial standard errors."""
import csv
import math
import os
import subprocess
import tempfile

import numpy as np
import pytest

import stickslip as ss
from conftest import cli_json, without_run_metadata

CLI = os.environ.get("STICKSLIP_CLI")
BOX = {"x": (0.01233, 0.01245), "y": (-0.0003, 0.0003)}


def test_basin_fractions_threads_and_the_cli():
    p = ss.Parameters().replace(sigma2=86.85)
    a = ss.basin(p, samples=24, seed=3, box=BOX, t_end=300, chunk=4, threads=1)
    b = ss.basin(p, samples=24, seed=3, box=BOX, t_end=300, chunk=4, threads=2)
    assert np.array_equal(a["label"], b["label"])
    assert np.array_equal(a["initial_states"], b["initial_states"])
    pt = a["points"][0]
    assert pt["samples"] == 24
    total = pt["undecided"] + sum(x["fraction"] for x in pt["attractors"])
    assert total == pytest.approx(1.0)
    for x in pt["attractors"]:
        f = x["fraction"]
        assert x["standard_error"] == pytest.approx(math.sqrt(f * (1 - f) / 24))
        assert x["count"] == int(np.sum(a["label"][0] == x["label"]))
    assert a["metadata"]["seeds"] == [3]
    if CLI is None:
        pytest.skip("STICKSLIP_CLI not set")
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "run")
        subprocess.run([CLI, "basin", "--set", "sigma2=86.85", "--box", "x:0.01233:0.01245",
                        "--box", "y:-0.0003:0.0003", "--samples", "24", "--seed", "3",
                        "--t-end", "300", "--chunk", "4", "--no-figures", "--quiet",
                        "--out", out], check=True)
        with open(os.path.join(out, "samples.csv")) as f:
            rows = list(csv.DictReader(f))
        labels = [int(float(r["label"])) for r in rows]
        assert labels == a["label"][0].tolist()


def test_map_shapes_and_linear_stability():
    m = ss.map(x="sigma2", x_range=(60, 110), nx=4, y="vb", y_range=(0.001, 0.003), ny=2,
               t_end=300, threads=2)
    assert m["kind"].shape == (2, 4)
    assert m["x"].tolist() == pytest.approx([60, 60 + 50 / 3, 60 + 100 / 3, 110])
    # An equilibrium cell is linearly stable (the chart's label 0).
    assert np.all(m["linear_label"][m["kind"] == 0] == 0)
    with pytest.raises(ss.InputError, match=r"^x and y name the same parameter \(sigma2\)$"):
        ss.map(x="sigma2", y="sigma2", nx=2, ny=2)


def test_basin_and_map_summaries_are_the_clis():
    # One assembly (io/summaries.hpp) for both front ends: Python's basin dict without its arrays,
    # and map's "summary", are the CLI's --json summaries (one process, the same threads).
    if CLI is None:
        pytest.skip("STICKSLIP_CLI not set")
    py = ss.basin(samples=8, seed=3, box={"y": (0, 0.002)}, t_end=20, threads=1)
    cli = cli_json("basin", "--samples", "8", "--seed", "3", "--box", "y:0:0.002", "--t-end", "20",
                   "--threads", "1", "--no-figures")
    summary = {k: v for k, v in py.items() if not isinstance(v, np.ndarray)}
    assert without_run_metadata(summary) == without_run_metadata(cli)
    assert summary["plane"] == ["x", "y"] and summary["processes"] == 1  # one box: the first two states
    m = ss.map(nx=3, ny=2, t_end=20, threads=1, continue_=True, initial={"x": 0.011})
    cli = cli_json("map", "--nx", "3", "--ny", "2", "--t-end", "20", "--threads", "1", "--continue",
                   "--initial", "x=0.011", "--no-figures")
    assert without_run_metadata(m["summary"]) == without_run_metadata(cli)
    assert m["summary"]["continue"] is True and m["summary"]["cells"] == 6
