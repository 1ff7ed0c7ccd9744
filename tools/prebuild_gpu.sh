#!/usr/bin/env bash
# Builds the CUDA binaries here (nvcc compiles for sm_90 without a GPU) into prebuilt/ (ignored
# by git), for the device tool to carry: a device call then skips its ~150 s build.
#   bash tools/prebuild_gpu.sh            # then run(..., carry=["prebuilt"])
# prebuilt/ holds bin/hopper, bin/backend_tests, the one library the device machine lacks
# (yaml-cpp 0.7 of Debian 12) and the source digest; tools/device_build.sh uses it there when
# the digest matches, else builds from source.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD:-/tmp/bcuda}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DHOPPER_ENABLE_CUDA=ON -DHOPPER_SKIP_GPU_TESTS=OFF > /dev/null
ninja -C "$build" hopper backend_tests
rm -rf prebuilt && mkdir -p prebuilt/bin prebuilt/lib
cp "$build/hopper" "$build/tests/backend_tests" prebuilt/bin/
cp -L "$(ldd "$build/hopper" | awk '/libyaml-cpp/ {print $3}')" prebuilt/lib/
bash tools/source_digest.sh > prebuilt/DIGEST
pwd > prebuilt/SOURCE_DIR  # compiled into the tests (their input files)
echo "prebuilt/ ready ($(du -sh prebuilt | cut -f1)), digest $(cat prebuilt/DIGEST)"
