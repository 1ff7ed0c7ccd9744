#!/usr/bin/env bash
# The test command of the README: installs the dependencies, builds, runs every test.
#   bash ci/test.sh                      # the GPU tests run where a GPU is visible, else are skipped
#                                        # (one line says so)
#   bash ci/test.sh --skip-gpu-tests     # builds the CUDA code but skips the GPU tests (CI)
#   bash ci/test.sh --require-gpu-tests  # a GPU machine: the GPU tests run, and fail without a GPU
set -euo pipefail
cd "$(dirname "$0")/.."
skip_gpu=auto
case "${1:-}" in
    --skip-gpu-tests) skip_gpu=ON ;;
    --require-gpu-tests) skip_gpu=OFF ;;
    "") ;;
    *) echo "usage: bash ci/test.sh [--skip-gpu-tests | --require-gpu-tests]" >&2; exit 2 ;;
esac
if [ "$skip_gpu" = auto ]; then
    if nvidia-smi -L 2>/dev/null | grep -q '^GPU '; then
        skip_gpu=OFF
    else
        skip_gpu=ON
        if command -v nvcc > /dev/null || [ -x /usr/local/cuda/bin/nvcc ]; then
            echo "ci/test.sh: no GPU visible (nvidia-smi): the CUDA backend is built, its GPU tests are skipped (--require-gpu-tests runs them)"
        fi
    fi
fi
bash ci/install_deps.sh
bash ci/build.sh -DHOPPER_SKIP_GPU_TESTS=$skip_gpu
# idle OpenMP threads sleep instead of spinning while other tests run beside them
export OMP_WAIT_POLICY=PASSIVE
ctest --test-dir build --output-on-failure -j "$(nproc)" --timeout 900
