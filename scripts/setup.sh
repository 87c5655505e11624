#!/usr/bin/env bash
# Installs robicp's dependencies (Debian 12 packages; needs root or sudo), builds it into build/ and installs the
# Python package robicp for the system's Python (/usr/bin/python3, in /usr/local/lib/python3.X/dist-packages).
set -euo pipefail
cd "$(dirname "$0")/.."
PKGS=(g++ cmake ninja-build pkg-config libeigen3-dev libnanoflann-dev libyaml-cpp-dev libcli11-dev
      libgtest-dev libgmock-dev libbenchmark-dev libsqlite3-dev libpng-dev gnuplot-nox
      pybind11-dev python3-dev python3-numpy python3-pytest)
SUDO=""; [ "$(id -u)" = 0 ] || SUDO=sudo
missing=()
for p in "${PKGS[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
# Debian's Python sees Debian's python3-numpy; a python3 earlier on the PATH (pyenv, conda) may not.
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DPython_EXECUTABLE=/usr/bin/python3
cmake --build build -j"$(nproc)"
$SUDO cmake --install build --component python
