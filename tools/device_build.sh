#!/usr/bin/env bash
# On the device machine: build-gpu/hopper and build-gpu/tests/backend_tests, from a carried
# prebuilt/ (tools/prebuild_gpu.sh) when it was built from these very sources, else by CMake.
# The prebuilt binaries need the carried library: callers export
# LD_LIBRARY_PATH=$PWD/prebuilt/lib (harmless for a CMake build, which links the machine's own).
set -uo pipefail
if [[ -f prebuilt/DIGEST && "$(cat prebuilt/DIGEST)" == "$(bash tools/source_digest.sh)" ]]; then
    mkdir -p build-gpu/tests
    cp prebuilt/bin/hopper build-gpu/hopper
    cp prebuilt/bin/backend_tests build-gpu/tests/backend_tests
    export LD_LIBRARY_PATH="$PWD/prebuilt/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"  # for the check below
    # the tests find their input files under the source folder they were built from
    src=$(cat prebuilt/SOURCE_DIR)
    [[ -n "$src" && ! -e "$src" ]] && mkdir -p "$(dirname "$src")" && ln -s "$PWD" "$src"
    if build-gpu/hopper --help > /dev/null 2>&1; then
        echo "using the prebuilt binaries (digest $(cat prebuilt/DIGEST))"
        exit 0
    fi
    echo "the prebuilt hopper does not run here; building. Why:"
    build-gpu/hopper --help 2>&1 | head -n 3
    ldd build-gpu/hopper | grep "not found"
    rm -f build-gpu/hopper build-gpu/tests/backend_tests  # newer than the sources: ninja would keep them
fi
{ cmake -S . -B build-gpu -G Ninja -DCMAKE_BUILD_TYPE=Release -DHOPPER_ENABLE_CUDA=ON -DHOPPER_SKIP_GPU_TESTS=OFF &&
    cmake --build build-gpu -j 16 --target hopper backend_tests; } > /tmp/build.log 2>&1 ||
    { tail -30 /tmp/build.log; exit 1; }
echo "built from source"
