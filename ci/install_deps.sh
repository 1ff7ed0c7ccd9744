#!/usr/bin/env bash
# Installs the Debian 12 packages hopper builds and tests with (run as root).
set -euo pipefail
packages=(build-essential cmake ninja-build pkg-config libyaml-cpp-dev libcli11-dev libfmt-dev
          libhdf5-dev libgtest-dev libmetis-dev libopenmpi-dev openmpi-bin clang-format python3 python3-numpy python3-h5py python3-scipy python3-matplotlib python3-yaml)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
