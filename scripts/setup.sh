#!/usr/bin/env bash
# Installs the Debian 12 packages multigrain needs, or prints the exact apt-get line when not root.
set -euo pipefail
packages=(build-essential cmake ninja-build ccache pkg-config
  libgsl-dev libeigen3-dev libhdf5-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libfmt-dev
  python3-matplotlib python3-jinja2
  python3-dev python3-numpy python3-pybind11 pybind11-dev python3-pytest  # python/ (import multigrain)
  clang libclang-rt-14-dev  # clang and libFuzzer: the fuzz targets (verification/fuzz)
  valgrind  # cachegrind: the instruction counts of benchmarks/compare.py
  gfortran  # examples/fortran: the C interface called from Fortran (verification/install_test.sh)
  chromium)  # headless: the report opened in a browser (reports/browser_test.py)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
if [ "$(id -u)" -ne 0 ]; then
  echo "multigrain: missing system packages. Install them with:" >&2
  echo "  sudo apt-get install -y ${missing[*]}" >&2
  exit 1
fi
echo "multigrain: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get install -y -q "${missing[@]}" >/dev/null 2>&1 || { apt-get update -q >/dev/null && apt-get install -y -q "${missing[@]}" >/dev/null; }
