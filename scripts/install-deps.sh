#!/usr/bin/env bash
# Installs the Debian 12 packages taws builds with. Safe to run again.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libembree-dev libtbb-dev libyaml-cpp-dev zlib1g-dev
  libnanoflann-dev libcli11-dev nlohmann-json3-dev libsqlite3-dev
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev libboost-graph-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libopenmpi-dev openmpi-bin
  clang clang-format clang-tidy libclang-rt-14-dev librsvg2-bin
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
sudo=""
if [[ $(id -u) -ne 0 ]]; then sudo="sudo"; fi
echo "install-deps: installing ${missing[*]}"
$sudo apt-get update
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}"
