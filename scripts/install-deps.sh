#!/usr/bin/env bash
# Installs every Debian (bookworm) package the toolkit needs. Safe to run twice:
# it skips apt entirely when everything is already installed.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev
  coinor-libipopt-dev liblapack-dev libblas-dev
  libompl-dev libboost-filesystem-dev libboost-serialization-dev libboost-system-dev
  libbullet-dev libmujoco-dev libqhull-dev libosmesa6-dev libpng-dev libcairo2-dev
  libgtest-dev libbenchmark-dev nlohmann-json3-dev libcli11-dev libtbb-dev
  libtet1.5-dev
  clang-14 libclang-rt-14-dev
  python3-dev python3-pybind11 pybind11-dev python3-numpy python3-pytest python3-distributed
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO apt-get update -q
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
