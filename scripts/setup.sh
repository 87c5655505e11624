#!/usr/bin/env bash
# Installs robicp's dependencies (Debian 12 packages; needs root or sudo) and builds it into build/.
set -euo pipefail
cd "$(dirname "$0")/.."
PKGS=(g++ cmake ninja-build pkg-config libeigen3-dev libnanoflann-dev libyaml-cpp-dev libcli11-dev
      libgtest-dev libgmock-dev libbenchmark-dev libsqlite3-dev gnuplot-nox)
missing=()
for p in "${PKGS[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" = 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
