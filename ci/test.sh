#!/usr/bin/env bash
# The test command of the README: installs the dependencies, builds, runs every test.
set -euo pipefail
cd "$(dirname "$0")/.."
bash ci/install_deps.sh
bash ci/build.sh
# idle OpenMP threads sleep instead of spinning while other tests run beside them
export OMP_WAIT_POLICY=PASSIVE
ctest --test-dir build --output-on-failure -j "$(nproc)" --timeout 900
