"""Shared helpers of the Python tests: the built CLI (for parity) and JSON comparison.

CTest sets PYTHONPATH to <build>/python and STICKSLIP_CLI to the built `stickslip` binary
(python/CMakeLists.txt).
"""
import json
import os
import subprocess

import pytest


def cli_path():
    path = os.environ.get("STICKSLIP_CLI")
    if not path or not os.path.exists(path):
        pytest.skip("STICKSLIP_CLI not set (the CLI is not built)")
    return path


def run_cli(*args):
    """Run the CLI; return (exit code, stdout, stderr)."""
    r = subprocess.run([cli_path(), *args], capture_output=True, text=True, timeout=60)
    return r.returncode, r.stdout, r.stderr


def cli_json(*args):
    code, out, err = run_cli(*args, "--json", "--quiet")
    assert code == 0, err
    return json.loads(out)


def cli_error(*args):
    """The one-line message of a CLI run that fails with bad input (exit 2)."""
    code, out, err = run_cli(*args, "--quiet")
    assert code == 2, (code, out, err)
    prefix = "stickslip: error: "
    assert err.startswith(prefix), err
    return err[len(prefix):].rstrip("\n")


def without_run_metadata(summary):
    """A --json summary without what differs between any two runs (time stamp, argv)."""
    s = json.loads(json.dumps(summary))
    s["metadata"].pop("created_utc")
    s["metadata"].pop("argv")
    return s


def respelled(cli_message, spellings):
    """The CLI's message with its options spelled as Python's arguments: each (cli, python) pair of
    `spellings` replaced, e.g. ("--rtol 1", "rtol=1"). Python names its own arguments; the rest of
    the message is the CLI's (both come from one check of the library's request)."""
    for cli, py in spellings:
        assert cli in cli_message, (cli, cli_message)
        cli_message = cli_message.replace(cli, py)
    return cli_message
