#!/usr/bin/env bash
# The test command of the README: installs the dependencies, builds, runs every test.
#   bash ci/test.sh                    # a CUDA build runs its GPU tests and fails without a GPU
#   bash ci/test.sh --skip-gpu-tests   # builds the CUDA code but skips the GPU tests (CI)
set -euo pipefail
cd "$(dirname "$0")/.."
skip_gpu=OFF
if [ "${1:-}" = "--skip-gpu-tests" ]; then skip_gpu=ON; fi
bash ci/install_deps.sh
bash ci/build.sh -DHOPPER_SKIP_GPU_TESTS=$skip_gpu
# idle OpenMP threads sleep instead of spinning while other tests run beside them
export OMP_WAIT_POLICY=PASSIVE
ctest --test-dir build --output-on-failure -j "$(nproc)" --timeout 900
