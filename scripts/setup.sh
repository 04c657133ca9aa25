#!/usr/bin/env bash
# Installs every Debian package formbench needs; does nothing when all are present.
# Safe to run again. Needs root (or sudo) only when something is missing.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev            # lib, policy: dense linear algebra, MLP inference
  libcgal-dev libgmp-dev libmpfr-dev   # lib: exact polygons; milp: GMP rationals for certificates
  libboost-dev             # CGAL's dependency
  libsuitesparse-dev       # milp: sparse factorisations
  coinor-libipopt-dev      # milp: Euclidean polish
  qsopt-ex                 # milp: esolver, exact rational LP (last step of the exact re-solve)
  libnlopt-cxx-dev         # policy: derivative-free tuning of scripted gains
  coinor-cbc               # tests/bench: independent MILP cross-check
  nlohmann-json3-dev       # instance/weights/summary JSON
  libcli11-dev             # command line
  libfmt-dev               # formatting
  libgtest-dev googletest  # tests
  python3-torch python3-numpy  # tools: PyTorch parity fixtures and policy export
  python3-scipy            # bench-milp --solvers highs (scipy.optimize.milp is HiGHS) and its test
  python3-dev              # python: headers of the formbench Python package
  pybind11-dev             # python: the C++ side of the bindings
  python3-pybind11         # python: pybind11 for /usr/bin/python3
  python3-pytest           # python: the package's test suites (in make test)
  python3-venv python3-pip # python: offline install into a virtualenv (.ci/run)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "setup: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null 2>&1 || { echo "setup: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  SUDO="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
