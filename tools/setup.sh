#!/usr/bin/env bash
# tools/setup.sh: installs exodyn's build dependencies where missing (Debian 12 packages),
# then configures and builds the project into build/ (Release).
#
#   bash tools/setup.sh
#
# Idempotent: packages already installed are left alone (apt is not called at all when
# nothing is missing), and a second build only rebuilds what changed. Needs root or sudo
# only when a package is missing. On another distribution, install the equivalents of
# PACKAGES below yourself and run with EXODYN_SKIP_PACKAGES=1.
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
)

installed() { [[ "$(dpkg-query -W -f='${db:Status-Status}' "$1" 2>/dev/null)" == installed ]]; }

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
    "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
    for p in "${missing[@]}"; do installed "$p" || die "package $p is still not installed"; done
    say "packages installed in $((SECONDS - start)) s"
  fi
fi

for tool in cmake c++; do command -v "$tool" >/dev/null || die "$tool not found on PATH"; done

jobs=$(nproc 2>/dev/null || echo 2)
start=$SECONDS
say "cmake -S . -B build -DCMAKE_BUILD_TYPE=Release"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
say "cmake --build build -j$jobs"
cmake --build build -j"$jobs"
say "built in $((SECONDS - start)) s"
