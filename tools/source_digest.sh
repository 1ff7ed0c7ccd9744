#!/usr/bin/env bash
# A digest of everything the GPU build compiles (CMake files, src, cuda, mpi, tests): a
# prebuilt binary is used on the device only while its digest matches the sources there (C
# locale: the same order on every machine).
cd "$(dirname "$0")/.." && export LC_ALL=C && find CMakeLists.txt src cuda mpi tests -type f \( -name '*.cpp' -o -name '*.hpp' \
    -o -name '*.cu' -o -name '*.cuh' -o -name '*.h' -o -name 'CMakeLists.txt' \) -print0 2>/dev/null |
    sort -z | xargs -0 sha1sum | sha1sum | cut -d' ' -f1
