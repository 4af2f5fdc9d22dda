#!/usr/bin/env bash
# Installs the Debian 12 packages asmc needs, only those missing (idempotent).
set -euo pipefail
packages=(build-essential cmake ninja-build pkg-config libeigen3-dev libcgal-dev
  libsuitesparse-dev libboost-all-dev catch2 librapidcheck-dev libginac-dev
  libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libfftw3-dev gnuplot-nox libbenchmark-dev
  python3-scipy python3-numpy openmpi-bin libopenmpi-dev lcov)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "asmc: installing missing Debian packages: ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
