#!/usr/bin/env bash
# tools/setup.sh: installs exodyn's build dependencies where missing (Debian 12 packages),
# then configures and builds the project into build/ (Release), and prints how long each
# part took.
#
#   bash tools/setup.sh                 everything: all the packages below, then the library's
#                                       tests, exosim and its tests, the benchmarks, and the
#                                       Python package in the venv build/venv (nanobind,
#                                       scikit-build-core, pytest from PyPI; docs/python.md;
#                                       EXODYN_BUILD_PYTHON=0 leaves it out)
#   bash tools/setup.sh --only exosim   only exosim (build/bin/exosim) and what it needs: the
#                                       compiler, CMake, Eigen, yaml-cpp, CLI11 and CVODE and ARKODE (their
#                                       runtime libraries, plus the headers of libsundials-dev
#                                       unpacked under build/_deps/ when that package is not
#                                       installed: it would bring MPI, PETSc and gfortran along)
#
# Idempotent: packages already installed are left alone (apt is not called at all when
# nothing is missing), and a second build only rebuilds what changed; --only exosim keeps the
# configuration of a build/ that exists and builds just its exosim. Needs root or sudo only
# when a package is missing. On another distribution, install the equivalents of PACKAGES
# below yourself and run with EXODYN_SKIP_PACKAGES=1.
set -euo pipefail

say() { printf '[setup] %s\n' "$*"; }
die() { printf '[setup] ERROR: %s\n' "$*" >&2; exit 1; }
trap 'die "command failed (exit $?) at tools/setup.sh:$LINENO: $BASH_COMMAND"' ERR

cd "$(dirname "${BASH_SOURCE[0]}")/.."
say "project: $(pwd)"

PACKAGES=(
  build-essential   # g++, make
  cmake
  libeigen3-dev     # the library's only dependency
  libyaml-cpp-dev   # exosim configs; the tests' JSON reference data
  libcli11-dev      # exosim's command line
  catch2            # unit tests (2.13)
  libsundials-dev   # time integration (exodyn::sim)
  libbenchmark-dev  # benchmarks (bench/)
  python3           # the tests' checkers (tests/cli), tools/oracle
  python3-sympy     # the tests of `exosim equations` (its SymPy output, the oracle); tools/oracle
  python3-numpy     # tools/oracle
  python3-yaml      # the tests that read configs from Python (equations, --print-config)
  python3-matplotlib  # tools/plot.py and its test
  python3-scipy     # examples/design/optimize_knee.py (L-BFGS-B) and its test
  chromium          # the browser.* tests of exosim animate's viewer (tests/browser); its GIF/PNG export
  ffmpeg            # exosim animate -o run.gif / run.mp4 (docs/viewer.md) and browser.export
  python3-venv      # the Python package's virtual environment (build/venv, docs/python.md)
  python3-dev       # Python.h, for the Python package's extension module
  python3-dask      # exodyn.sweep on a Dask cluster and its test (docs/sweep.md)
  python3-distributed  # dask.distributed: Client, LocalCluster
)

# --only exosim: exosim's packages; CVODE as below.
EXOSIM_PACKAGES=(build-essential cmake libeigen3-dev libyaml-cpp-dev libcli11-dev)

only=""
while [[ $# -gt 0 ]]; do
  case $1 in
    --only) [[ $# -ge 2 ]] || die "--only needs a target (exosim)"; only=$2; shift 2 ;;
    --only=*) only=${1#--only=}; shift ;;
    -h|--help) sed -n '2,21p' "${BASH_SOURCE[0]}"; exit 0 ;;
    *) die "unknown argument '$1' (usage: bash tools/setup.sh [--only exosim])" ;;
  esac
done
[[ -z "$only" || "$only" == exosim ]] || die "--only takes exosim, not '$only'"

installed() { [[ "$(dpkg-query -W -f='${db:Status-Status}' "$1" 2>/dev/null)" == installed ]]; }

setup_start=$SECONDS
cmake_args=()
cvode_headers=""  # --only exosim without libsundials-dev: where its headers are unpacked
if [[ -n "$only" ]]; then
  PACKAGES=("${EXOSIM_PACKAGES[@]}")
  if [[ "${EXODYN_SKIP_PACKAGES:-0}" == 1 ]] || installed libsundials-dev; then
    PACKAGES+=(libsundials-dev)
  else
    # libsundials_cvodes.so.6 (CVODES: CVODE with forward sensitivities, exosim run
    # --sensitivity) holds every module of CVODE that exosim uses (method bdf, adams);
    # libsundials_arkode.so.5 ARKODE's, for method erk (cmake/exodynFindCvode.cmake)
    PACKAGES+=(libsundials-cvodes6 libsundials-arkode5)
    cvode_headers=build/_deps/libsundials-dev
  fi
fi

if [[ "${EXODYN_SKIP_PACKAGES:-0}" == 1 ]]; then
  say "EXODYN_SKIP_PACKAGES=1: not checking system packages"
else
  command -v dpkg-query >/dev/null ||
    die "dpkg-query not found: this script installs Debian 12 packages. Install the equivalents of: ${PACKAGES[*]}, then rerun with EXODYN_SKIP_PACKAGES=1"
  missing=()
  for p in "${PACKAGES[@]}"; do installed "$p" || missing+=("$p"); done
  if [[ ${#missing[@]} -eq 0 ]]; then
    say "all ${#PACKAGES[@]} packages already installed"
  else
    say "missing packages: ${missing[*]}"
    sudo=()
    if [[ $(id -u) -ne 0 ]]; then
      command -v sudo >/dev/null || die "not root and no sudo: install as root: apt-get install ${missing[*]}"
      sudo=(sudo)
    fi
    start=$SECONDS
    say "apt-get update"
    "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
    say "apt-get install -y --no-install-recommends ${missing[*]}"
    # --force-unsafe-io: dpkg does not sync every file it unpacks (as in Debian's container
    # images); most of a fresh install's time is otherwise spent waiting for the disk.
    "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
      -o Dpkg::Options::=--force-unsafe-io "${missing[@]}"
    for p in "${missing[@]}"; do installed "$p" || die "package $p is still not installed"; done
    say "packages installed in $((SECONDS - start)) s"
  fi
fi

for tool in cmake c++; do command -v "$tool" >/dev/null || die "$tool not found on PATH"; done

if [[ -n "$cvode_headers" ]]; then
  if [[ ! -f "$cvode_headers/usr/include/cvode/cvode.h" ]]; then
    start=$SECONDS
    mkdir -p build/_deps/download
    rm -f build/_deps/download/libsundials-dev_*.deb
    say "apt-get download libsundials-dev (its headers only, into $cvode_headers)"
    (cd build/_deps/download && apt-get download -q libsundials-dev) ||
      die "apt-get download libsundials-dev failed (run apt-get update, or install libsundials-dev)"
    rm -rf "$cvode_headers"
    dpkg-deb -x build/_deps/download/libsundials-dev_*.deb "$cvode_headers"
    say "CVODE headers unpacked in $((SECONDS - start)) s"
  fi
  cmake_args+=("-DEXODYN_CVODE_INCLUDE_DIR=$(pwd)/$cvode_headers/usr/include")
fi

# The Python package (docs/python.md), full mode only: a virtual environment build/venv on
# Debian's python3 (whose own site refuses pip, PEP 668), seeing its system packages (NumPy,
# Matplotlib), with nanobind, scikit-build-core and pytest from PyPI; the module is built with
# the rest into build/python/exodyn, which the venv imports (build/venv/.../exodyn-build.pth).
venv=build/venv
venv_python=""
if [[ -z "$only" && "${EXODYN_BUILD_PYTHON:-1}" == 1 ]]; then
  start=$SECONDS
  host_python=${EXODYN_PYTHON:-/usr/bin/python3}
  [[ -x "$host_python" ]] || host_python=$(command -v python3) || die "python3 not found"
  if [[ ! -x "$venv/bin/python" ]]; then
    say "python: $host_python -m venv --system-site-packages $venv"
    "$host_python" -m venv --system-site-packages "$venv" || die "cannot create $venv (Debian: apt-get install python3-venv)"
  fi
  venv_python=$(pwd)/$venv/bin/python
  python_ok=1
  if ! "$venv_python" -c 'import nanobind, scikit_build_core, pytest' 2>/dev/null; then
    say "python: pip install nanobind scikit-build-core pytest (into $venv)"
    if ! "$venv_python" -m pip install -q --disable-pip-version-check --retries 1 \
         "nanobind>=2.2" "scikit-build-core>=0.10" "pytest>=7"; then
      # Without PyPI (offline, or a TLS proxy this machine does not trust) the rest still builds
      # and is tested; the python.* tests are then one skipped test that says why.
      python_ok=0
      say "WARNING: pip install into $venv failed (nanobind and scikit-build-core come from PyPI, which"
      say "WARNING: this machine could not reach): the Python package is not built and its tests are"
      say "WARNING: skipped (ctest shows python.unavailable). Rerun tools/setup.sh once PyPI is reachable."
    fi
  fi
  # pyarrow (optional): exodyn.sweep's Parquet output (docs/sweep.md); Debian 12 has no Arrow.
  # Below 18: later wheels need NumPy 2, Debian's is 1.24. Without it the Parquet test is skipped.
  if [[ $python_ok == 1 ]] && ! "$venv_python" -c 'import pyarrow' 2>/dev/null; then
    say "python: pip install 'pyarrow<18' (into $venv; optional)"
    "$venv_python" -m pip install -q --disable-pip-version-check --retries 1 "pyarrow<18" ||
      say "WARNING: pip install pyarrow failed: exodyn.sweep's Parquet output is not tested (python.sweep skips it)"
  fi
  if [[ $python_ok == 1 ]]; then
    cmake_args+=(-DEXODYN_BUILD_PYTHON=ON "-DPython_EXECUTABLE=$venv_python" -UEXODYN_PYTHON_UNAVAILABLE)
    say "python: venv ready in $((SECONDS - start)) s"
  else
    venv_python=""
    cmake_args+=(-DEXODYN_BUILD_PYTHON=OFF "-DEXODYN_PYTHON_UNAVAILABLE=pip could not install nanobind and scikit-build-core from PyPI")
  fi
fi

jobs=$(nproc 2>/dev/null || echo 2)
start=$SECONDS
if [[ -n "$only" ]]; then
  # A fresh build/ gets exosim alone; an existing one keeps its configuration.
  if [[ ! -f build/CMakeCache.txt ]]; then
    cmake_args+=(-DEXODYN_BUILD_TESTS=OFF -DEXODYN_BUILD_BENCH=OFF)
  fi
  build_args=(--target exosim)
else
  cmake_args+=(-DEXODYN_BUILD_TESTS=ON -DEXODYN_BUILD_BENCH=ON)
  build_args=()
fi
say "cmake -S . -B build -DCMAKE_BUILD_TYPE=Release ${cmake_args[*]}"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "${cmake_args[@]}"
configured=$SECONDS
say "cmake --build build -j$jobs ${build_args[*]}"
cmake --build build -j"$jobs" "${build_args[@]}"
say "configured in $((configured - start)) s, built in $((SECONDS - configured)) s${only:+ (only $only)}"
if [[ -n "$venv_python" ]]; then
  # "Installs" the built package into the venv as a path entry (like pip install -e): always
  # the build's current module. pip install . builds a wheel instead (docs/python.md).
  site=$("$venv_python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
  printf '%s\n' "$(pwd)/build/python" > "$site/exodyn-build.pth"
  "$venv_python" -c 'import exodyn' || die "import exodyn failed in $venv"
  say "python: exodyn installed in $venv (source $venv/bin/activate)"
fi
say "setup took $((SECONDS - setup_start)) s in all"
