"""The package itself: every public name of the compiled core is exported, the version is the
CLI's, stickslip.plot is imported lazily."""
import subprocess
import sys

import stickslip as ss
from stickslip import _core
from conftest import run_cli


def test_every_core_name_is_exported():
    public = {n for n in dir(_core) if not n.startswith("_")}
    assert public <= set(ss.__all__), public - set(ss.__all__)
    assert all(hasattr(ss, n) for n in ss.__all__)


def test_version_is_the_cli_version():
    code, out, _ = run_cli("--version")
    assert code == 0 and out.split() == ["stickslip", ss.__version__]


def test_the_pip_package_has_the_version_of_the_build():
    # pyproject.toml's version (what pip installs) is CMakeLists.txt's project VERSION.
    import os
    import re
    root = os.environ["STICKSLIP_SOURCE_DIR"]
    with open(os.path.join(root, "pyproject.toml")) as f:
        pip_version = re.search(r'^version = "([^"]+)"', f.read(), re.M).group(1)
    with open(os.path.join(root, "CMakeLists.txt")) as f:
        cmake_version = re.search(r"project\(stickslip VERSION ([0-9.]+)", f.read()).group(1)
    assert pip_version == cmake_version
    assert ss.__version__.startswith(cmake_version)


def test_input_error_is_a_value_error():
    assert issubclass(ss.InputError, ValueError)
    assert ss.InputError.__module__ == "stickslip"


def test_import_does_not_load_matplotlib():
    # stickslip.plot is imported on first use only (stickslip.__getattr__), so a bare import
    # stays fast and works where matplotlib is missing.
    code = "import sys, stickslip; assert 'matplotlib' not in sys.modules, 'matplotlib loaded'"
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr


def test_every_public_name_class_member_and_function_has_a_docstring():
    # The reference site (docs/api/python.md, autodoc) documents what has a docstring: every name
    # of stickslip.__all__, and every public property and method of its classes, has one that says
    # more than a signature.
    import inspect
    missing = []
    for name in ss.__all__:
        obj = getattr(ss, name)
        if not (obj.__doc__ or "").strip():
            missing.append(name)
        if not inspect.isclass(obj):
            continue
        for key, member in vars(obj).items():
            if key.startswith("_") or not (isinstance(member, property) or callable(member)):
                continue
            lines = [line for line in (member.__doc__ or "").strip().splitlines() if line.strip()]
            if not lines or (callable(member) and len(lines) == 1 and lines[0].startswith(key + "(")):
                missing.append(name + "." + key)
    assert missing == []
