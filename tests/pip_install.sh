#!/usr/bin/env bash
# `pip install .` into a fresh virtual environment (python3 -m venv --system-site-packages:
# Debian's numpy and matplotlib; Debian's pip and setuptools, no package index), with the module
# already built in the build folder (STICKSLIP_BUILD_DIR, STICKSLIP_NO_BUILD: the other tests run
# beside it, and a build would relink the module under them); then,
# from another folder and without PYTHONPATH, `import stickslip` finds the installed package, its
# plot module imports, and it computes the paper's Hopf point S2. Uninstalls again.
# Usage: pip_install.sh PYTHON SOURCE_DIR BUILD_DIR WORK_DIR
set -euo pipefail
trap 'echo "pip_install.sh: failed at line $LINENO: $BASH_COMMAND" >&2' ERR
python=$1
src=$2
build=$3
work=$4
rm -rf "$work"
mkdir -p "$work"
"$python" -m venv --system-site-packages "$work/venv"
STICKSLIP_BUILD_DIR="$build" STICKSLIP_NO_BUILD=1 "$work/venv/bin/pip" install --quiet --no-build-isolation --no-index "$src"
cd "$work"
env -u PYTHONPATH "$work/venv/bin/python" - <<'PY'
import os
import sys

import stickslip as ss
import stickslip.plot  # noqa: F401  (the figures' module is installed with the package)

site = os.path.realpath(os.path.join(sys.prefix, "lib"))
assert os.path.realpath(ss.__file__).startswith(site), ss.__file__
values = ss.hopf_points(ss.Parameters(vb=1.75e-3), "sigma2", 80, 90).values
assert abs(values[0] - 86.7572) < 1e-4, values  # the paper's S2 (MODEL.md: sigma2 = 86.7572)
print("pip_install: stickslip", ss.__version__, "from", os.path.dirname(ss.__file__))
PY
"$work/venv/bin/pip" uninstall --quiet --yes stickslip
