#!/usr/bin/env bash
# The GPU checks of the CUDA backend, in one go on a machine with a GPU (the device tool runs
# it from the repository root; logs go to $OUT, default ./device-out):
#   build (CUDA on, GPU tests required) -> backend tests -> a 200-replica ensemble of the
#   tiny hopper -> the benchmark tables -> compute-sanitizer memcheck and racecheck on the
#   short backend tests. Each step runs even if an earlier one failed; the summary is last.
set -uo pipefail
OUT=${OUT:-device-out}
mkdir -p "$OUT"
STEPS=${STEPS:-build tests ensemble bench sanitizer}
summary=()
step() {  # name, time limit [s], command...
    local name=$1 limit=$2; shift 2
    [[ " $STEPS " == *" $name "* ]] || return 0
    local t0=$SECONDS
    timeout "$limit" "$@" > "$OUT/$name.log" 2>&1
    local rc=$?
    summary+=("$name: rc=$rc, $((SECONDS - t0)) s")
    tail -n 25 "$OUT/$name.log"
}
card=$(nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader); echo "$card"
step build 300 bash -c 'cmake -S . -B build-gpu -G Ninja -DCMAKE_BUILD_TYPE=Release -DDEM_ENABLE_CUDA=ON \
    -DDEM_SKIP_GPU_TESTS=OFF -DDEM_ENABLE_MPI=OFF && cmake --build build-gpu -j 16'
step tests 150 bash -c 'OMP_NUM_THREADS=4 build-gpu/tests/backend_tests'
step ensemble 120 bash -c 'build-gpu/hopper run input/test_tiny_hopper.yaml --backend cuda --replicas 200 \
    --out "$OUT/ensemble_cuda.h5" --overwrite --quiet'
step bench 240 bash -c 'build-gpu/hopper bench --backend cuda --scene input/flat_D3.yaml \
    --pile /tmp/flat_D3.pile.h5 --replicas 1 8 64 256 1024 --warmup 1000 --steps 2000'
step sanitizer 150 bash -c 'export HOPPER_TEST_STEPS=2000; for tool in memcheck racecheck; do
    compute-sanitizer --tool $tool --error-exitcode 9 build-gpu/tests/backend_tests \
      --gtest_filter="*ShortRun*/cuda:*Stored*/cuda" | tail -n 12 || exit 1; done'
{ echo "card: $card"; printf "%s\n" "${summary[@]}"; } | tee "$OUT/summary.txt"
