#!/usr/bin/env bash
# Installs, from Debian's packages, whatever peglab needs that this machine lacks.
# Needs root (or sudo); does nothing when everything is present.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config
  libbox2d-dev libbullet-dev libmujoco-dev libqhull-dev libode-dev libdart-dev libdart-collision-ode-dev
  libeigen3-dev libfmt-dev libcli11-dev libtomlplusplus-dev libtbb-dev libsqlite3-dev libboost-dev doctest-dev
  libbenchmark-dev python3-matplotlib python3-cmaes sqlite3
  libssl-dev pybind11-dev python3-dev python3-numpy python3-pytest python3-hypothesis chromium
  openmpi-bin libopenmpi-dev
  clang-format universal-ctags
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "peglab: installing missing Debian packages: ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update
"${sudo_cmd[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
