#!/usr/bin/env bash
# Install what is missing (Debian packages only), then configure and build what a user runs:
# the library, the CLI and the Python package (tools/ci.sh builds the rest).
# Idempotent: packages already present are not touched; `apt-get update` runs at most once.
# Usage: tools/setup.sh [BUILD_DIR]      (default: build)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev          # linear algebra, eigenvalues
  libboost-dev           # Boost.Math roots (toms748), Boost.Odeint (reference integrator)
  libcli11-dev           # command line
  libtomlplusplus-dev    # config files
  nlohmann-json3-dev     # JSON output
  libfmt-dev             # formatting
  libgtest-dev libgmock-dev libbenchmark-dev  # tests, benchmarks
  libsundials-dev        # CVODE, the reference implicit integrator
  libsiconos-numerics-dev  # LCP solvers (Lemke) of the contact modes: coulomb friction that sticks
  python3-siconos        # Siconos' simulation of a two-block chain: the reference of tests/test_coulomb_siconos
  python3 python3-numpy python3-matplotlib python3-pytest pybind11-dev python3-pybind11
  python3-scipy          # the independent oracle of the user-model example (examples/cpp/user_model)
  python3-dev            # Python.h for the compiled module stickslip._core (pybind11-dev does not pull it in)
  python3-nbclient python3-ipykernel python3-nbformat  # the notebooks of examples/notebooks, run as tests
  python3-venv python3-pip python3-setuptools python3-wheel  # pip install . into a venv (tests/pip_install.sh)
  doxygen python3-sphinx python3-breathe python3-myst-parser furo  # the reference site (target docs)
  openmpi-bin libopenmpi-dev  # mpirun and MPI for `stickslip basin|map` on many processes
  # tools/ci.sh: the sanitized build and the fuzzers (clang's AddressSanitizer, UBSan and libFuzzer
  # runtimes are in libclang-rt-14-dev; llvm gives llvm-symbolizer for readable reports; lld links
  # the sanitized executables in a quarter of GNU ld's time; unshare for the full-disk test is in
  # util-linux)
  clang libclang-rt-14-dev llvm lld util-linux
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSTICKSLIP_PYTHON=/usr/bin/python3 >&2
# What the main job needs (library, CLI, Python package) and nothing else: the tests, benchmarks
# and fuzzers are built by tools/ci.sh (CMakeLists.txt, target stickslip_user).
cmake --build "$build" -j "$(nproc)" --target stickslip_user >&2
