#!/usr/bin/env bash
# The first command of the README: installs the dependencies, builds, and runs the small
# default hopper (a few minutes on two cores); prints the avalanche size.
set -euo pipefail
cd "$(dirname "$0")/.."
bash ci/install_deps.sh
bash ci/build.sh
./build/hopper run input/small_hopper.yaml --out small_hopper.h5 --overwrite
