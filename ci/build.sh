#!/usr/bin/env bash
# Configures and builds hopper (Release) into build/ with the system's packages. The CUDA
# backend is built when nvcc is found (also at /usr/local/cuda). Extra arguments go to cmake.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DHOPPER_BUILD_TESTS=ON "$@"
cmake --build build -j "$(nproc)"
